// syscall() with SYS_gettid answered from a per-thread cache (thread_id_cache.h says why).
#include "transport/detail/thread_id_cache.h"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>
#include <cstdint>

namespace {

// Constant-initialised, so reading it is one thread-pointer-relative load: no TLS wrapper, no
// allocation, safe on any thread from its first instruction.
thread_local long cached_thread_id = 0;
std::atomic<std::uint64_t> answers{0};

using SyscallFunction = long (*)(long, ...);

// libc's syscall(), resolved on first use. Constant-initialised, not a function-local static
// with a dynamic initialiser, whose guard may wait on a futex through syscall() itself. Two
// threads that race to resolve it store the same pointer.
std::atomic<SyscallFunction> resolved_libc_syscall{nullptr};
SyscallFunction libc_syscall() {
  SyscallFunction f = resolved_libc_syscall.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<SyscallFunction>(::dlsym(RTLD_NEXT, "syscall"));
    resolved_libc_syscall.store(f, std::memory_order_release);
  }
  return f;
}

// At start-up: the child of a fork has one thread, a copy of the forking one, with its cache and
// a new id; and libc's syscall() is resolved before any thread may want it while another holds
// the dynamic linker's lock (dlsym takes it).
const bool initialised = [] {
  ::pthread_atfork(nullptr, nullptr, [] { cached_thread_id = 0; });
  return libc_syscall() != nullptr;
}();

}  // namespace

// Every argument of a system call is an integer register: reading six is what libc's own
// syscall() does, whatever the call takes.
extern "C" long syscall(long number, ...) noexcept {
  if (number == SYS_gettid) {
    if (cached_thread_id == 0) cached_thread_id = ::gettid();
    answers.fetch_add(1, std::memory_order_relaxed);
    return cached_thread_id;
  }
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& x : a) x = va_arg(args, long);
  va_end(args);
  return libc_syscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace farm::transport::detail {

bool thread_id_cache_in_use() {
  return initialised && ::dlsym(RTLD_DEFAULT, "syscall") == reinterpret_cast<void*>(&::syscall);
}

std::uint64_t thread_id_cache_answers() {
  return answers.load(std::memory_order_relaxed);
}

}  // namespace farm::transport::detail
