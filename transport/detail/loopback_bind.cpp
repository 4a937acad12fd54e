// bind() that keeps a loopback bus's sockets on 127.0.0.1 (loopback_bind.h says why).
#include "transport/detail/loopback_bind.h"

#include <arpa/inet.h>
#include <dlfcn.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

// Constant-initialised: one thread-pointer-relative load, safe on any thread.
thread_local bool loopback_only = false;

using BindFunction = int (*)(int, const sockaddr*, socklen_t);
std::atomic<BindFunction> resolved_libc_bind{nullptr};
BindFunction libc_bind() {
  BindFunction f = resolved_libc_bind.load(std::memory_order_acquire);
  if (f == nullptr) {
    f = reinterpret_cast<BindFunction>(::dlsym(RTLD_NEXT, "bind"));
    if (f == nullptr) {
      std::fputs("loopback_bind: libc's bind() not found (dlsym RTLD_NEXT)\n", stderr);
      std::abort();
    }
    resolved_libc_bind.store(f, std::memory_order_release);
  }
  return f;
}

// Resolved at start-up, before any thread may hold the dynamic linker's lock (dlsym takes it):
// a child forked from a threaded process that binds a socket must not call dlsym first.
const bool initialised = libc_bind() != nullptr;

}  // namespace

// Exported whatever the visibility the program is built with: the dynamic linker must find it
// in the executable for libddsc's calls to come here.
extern "C" __attribute__((visibility("default"))) int bind(int fd, const sockaddr* addr,
                                                           socklen_t length) noexcept {
  if (loopback_only && addr != nullptr && addr->sa_family == AF_INET &&
      length >= static_cast<socklen_t>(sizeof(sockaddr_in))) {
    sockaddr_in in;
    std::memcpy(&in, addr, sizeof in);
    if (in.sin_addr.s_addr == htonl(INADDR_ANY)) {
      in.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      return libc_bind()(fd, reinterpret_cast<const sockaddr*>(&in), sizeof in);
    }
  }
  return libc_bind()(fd, addr, length);
}

namespace farm::transport::detail {

LoopbackBindScope::LoopbackBindScope(bool on) : previous_(loopback_only) {
  if (on) loopback_only = true;
}

LoopbackBindScope::~LoopbackBindScope() {
  loopback_only = previous_;
}

bool loopback_bind_in_use() {
  return initialised && ::dlsym(RTLD_DEFAULT, "bind") == reinterpret_cast<void*>(&::bind);
}

}  // namespace farm::transport::detail
