// The thread-id cache behind syscall(SYS_gettid) (transport/detail/thread_id_cache.h): it is the
// syscall() this program resolves, it gives every thread, and a forked child, the id the kernel
// gives, it passes every other call through with its result and errno, and Fast DDS's receive
// path goes through it.
#include <errno.h>
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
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

// Asked twice on each thread: the second answer comes from the cache.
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
  EXPECT_GE(thread_id_cache_answers() - before, static_cast<std::uint64_t>(kSamples));
}

}  // namespace
}  // namespace farm::transport::testing
