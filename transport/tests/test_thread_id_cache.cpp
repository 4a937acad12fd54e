// The thread-id cache behind syscall(SYS_gettid) (transport/detail/thread_id_cache.h): it is the
// syscall() this program resolves, it gives every thread, and a forked child, the id the kernel
// gives, a second time without asking the kernel, it passes every other call through with its
// six arguments, result and errno, and Fast DDS's receive path goes through it.
#include <errno.h>
#include <gtest/gtest.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>
#include <thread>
#include <vector>

#include "transport/bus.h"
#include "transport/detail/thread_id_cache.h"
#include "transport_test_support.h"

namespace farm::transport::testing {
namespace {

using detail::thread_id_cache_answers;
using detail::thread_id_cache_in_use;

TEST(ThreadIdCache, IsTheSyscallThisProgramResolves) {
  EXPECT_TRUE(thread_id_cache_in_use());
}

// Each thread asks twice; both answers are its kernel id.
TEST(ThreadIdCache, EveryThreadGetsTheIdTheKernelGivesIt) {
  constexpr int kThreads = 6;
  std::array<long, kThreads> cached{};
  std::array<long, kThreads> kernel{};
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      const long first = ::syscall(SYS_gettid);
      cached[i] = ::syscall(SYS_gettid) == first ? first : -1;
      kernel[i] = ::gettid();
    });
  }
  for (auto& t : threads) t.join();
  std::set<long> distinct;
  for (int i = 0; i < kThreads; ++i) {
    EXPECT_EQ(cached[i], kernel[i]) << "thread " << i;
    distinct.insert(cached[i]);
  }
  EXPECT_EQ(distinct.size(), static_cast<std::size_t>(kThreads));
  EXPECT_EQ(::syscall(SYS_gettid), ::gettid());
  EXPECT_EQ(distinct.count(::gettid()), 0u);
}

// The parent's thread has its id cached when it forks; the child's one thread has a new id.
TEST(ThreadIdCache, AForkedChildGetsItsOwnId) {
  const long parent = ::syscall(SYS_gettid);
  ASSERT_EQ(parent, ::gettid());
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const long mine = ::syscall(SYS_gettid);
    ::_exit(mine == ::gettid() && mine != parent ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the child got its parent's thread id, or another";
  EXPECT_EQ(::syscall(SYS_gettid), parent);
}

#if defined(__x86_64__)
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_X86_64;
#else
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_AARCH64;
#endif

// Makes the kernel refuse gettid (EPERM) in this process from now on (seccomp; no privilege
// needed once no_new_privs is set). True if installed.
bool refuse_gettid() {
  sock_filter filter[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, kAuditArch, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_gettid, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | EPERM),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
  };
  sock_fprog program{static_cast<unsigned short>(sizeof filter / sizeof filter[0]), filter};
  return ::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) == 0 &&
         ::prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &program) == 0;
}

// Once a thread has its id, asking again makes no system call: in a child where the kernel
// now refuses gettid, the cache still answers, with the id it had.
TEST(ThreadIdCache, ASecondAnswerComesWithoutTheKernel) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const long warmed = ::syscall(SYS_gettid);
    if (warmed != ::gettid()) ::_exit(2);
    if (!refuse_gettid()) ::_exit(3);
    // glibc's gettid() cannot fail, so it sets no errno: it returns the kernel's -EPERM.
    if (::gettid() != -EPERM) ::_exit(4);  // the filter is in force
    ::_exit(::syscall(SYS_gettid) == warmed ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 3) GTEST_SKIP() << "this kernel refuses a seccomp filter";
  EXPECT_EQ(WEXITSTATUS(status), 0)
      << "1: the cache asked the kernel again; 2: a wrong first answer; 4: the filter did not "
         "apply";
}

TEST(ThreadIdCache, OtherCallsPassThroughWithTheirResultAndErrno) {
  EXPECT_EQ(::syscall(SYS_getppid), ::getppid());
  errno = 0;
  EXPECT_EQ(::syscall(SYS_close, -1), -1);
  EXPECT_EQ(errno, EBADF);
  int fds[2];
  ASSERT_EQ(::syscall(SYS_pipe2, fds, 0), 0);
  const char out[] = "six args";
  EXPECT_EQ(::syscall(SYS_write, fds[1], out, sizeof out), static_cast<long>(sizeof out));
  char in[sizeof out] = {};
  EXPECT_EQ(::syscall(SYS_read, fds[0], in, sizeof in), static_cast<long>(sizeof in));
  EXPECT_STREQ(in, out);
  ::close(fds[0]);
  ::close(fds[1]);
  errno = 0;
  EXPECT_EQ(::syscall(100000), -1);
  EXPECT_EQ(errno, ENOSYS);
}

// mmap takes six arguments; the sixth, the file offset, selects the second page of a memfd.
TEST(ThreadIdCache, ASixArgumentCallGetsItsSixthArgument) {
  const long page = ::sysconf(_SC_PAGESIZE);
  const int fd = ::memfd_create("thread_id_cache", 0);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, 2 * page), 0);
  const char second[] = "second page";
  ASSERT_EQ(::pwrite(fd, second, sizeof second, page), static_cast<ssize_t>(sizeof second));
  const long mapped = ::syscall(SYS_mmap, nullptr, page, PROT_READ, MAP_SHARED, fd, page);
  ASSERT_NE(mapped, -1) << std::strerror(errno);
  void* at = reinterpret_cast<void*>(mapped);
  EXPECT_STREQ(static_cast<const char*>(at), second);
  ::munmap(at, static_cast<std::size_t>(page));
  ::close(fd);
}

// Fast DDS asks for the thread id on every sample it receives (WriterProxy's debug checks);
// Debian's 2.9.1 asks eight times. Fewer than one answer a sample would mean its calls bypass
// the cache.
TEST(ThreadIdCache, FastDdsReceivingSamplesAsksTheCache) {
  DomainLease lease = lease_domain();
  auto sender = make_bus(options(Vendor::kFast, lease.id(), "sender"));
  auto receiver = make_bus(options(Vendor::kFast, lease.id(), "receiver"));
  Received r = subscribe(*receiver, {Topic::kTurbineCommand});
  sender->advertise(Topic::kTurbineCommand);
  ASSERT_TRUE(eventually([&] { return sender->matched_readers(Topic::kTurbineCommand) == 1; }));
  constexpr int kSamples = 50;
  const std::uint64_t before = thread_id_cache_answers();
  for (int i = 0; i < kSamples; ++i) sender->publish(command(i));
  ASSERT_TRUE(receive_until(*receiver, r, [&] { return r.commands.size() == kSamples; }));
  const std::uint64_t answered = thread_id_cache_answers() - before;
  EXPECT_GE(answered, static_cast<std::uint64_t>(kSamples));
  std::printf("%.1f thread ids asked a sample received\n",
              static_cast<double>(answered) / kSamples);
}

}  // namespace
}  // namespace farm::transport::testing
