// syscall() with SYS_gettid answered from a per-thread cache (thread_id_cache.h says why).
#include "transport/detail/thread_id_cache.h"

#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

// Forwarding reads six integer arguments whatever the call takes (below): what the system-call
// conventions of these two ABIs allow, and what glibc's own syscall() does on them.
#if !defined(__x86_64__) && !defined(__aarch64__)
#error "thread_id_cache.cpp forwards syscall() for x86-64 and AArch64 Linux only"
#endif

namespace {

// Constant-initialised, so reading it is one thread-pointer-relative load: no TLS wrapper, no
// allocation, safe on any thread from its first instruction.
thread_local long cached_thread_id = 0;
// For the tests, which check that Fast DDS asks the cache. Relaxed, and at tens of nanoseconds
// against the ~0.9 us system call each answer saves.
std::atomic<std::uint64_t> answers{0};

using SyscallFunction = long (*)(long, ...);

// libc's syscall(), resolved at start-up (below), or on first use by a static initialiser that
// runs before that. Constant-initialised, not a function-local static with a dynamic
// initialiser, whose guard may wait on a futex through syscall() itself. Two threads that race
// to resolve it store the same pointer.
std::atomic<SyscallFunction> resolved_libc_syscall{nullptr};
SyscallFunction libc_syscall() {
  SyscallFunction f = resolved_libc_syscall.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<SyscallFunction>(::dlsym(RTLD_NEXT, "syscall"));
    if (f == nullptr) {  // a statically linked program: there is no libc to forward to
      std::fputs("thread_id_cache: libc's syscall() not found (dlsym RTLD_NEXT)\n", stderr);
      std::abort();
    }
    resolved_libc_syscall.store(f, std::memory_order_release);
  }
  return f;
}

// At start-up: the child of a fork has one thread, a copy of the forking one, with its cache and
// a new id; and libc's syscall() is resolved before any thread may want it while another holds
// the dynamic linker's lock (dlsym takes it).
const bool initialised = [] {
  if (::pthread_atfork(nullptr, nullptr, [] { cached_thread_id = 0; }) != 0) {
    std::fputs("thread_id_cache: pthread_atfork failed\n", stderr);
    std::abort();
  }
  return libc_syscall() != nullptr;
}();

}  // namespace

// Exported whatever the visibility the program is built with: the dynamic linker must find it
// in the executable for libfastrtps's calls to come here.
extern "C" __attribute__((visibility("default"))) long syscall(long number, ...) noexcept {
  if (number == SYS_gettid) {
    if (cached_thread_id == 0) cached_thread_id = ::gettid();
    answers.fetch_add(1, std::memory_order_relaxed);
    return cached_thread_id;
  }
  // Every argument of a Linux system call is an integer register, at most six: reading six is
  // what libc's syscall() does, whatever the call takes (libstdc++'s futex waits pass all six).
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
