#pragma once
// Loopback-only sockets for a middleware that binds its receive sockets to every address.
//
// Why: BusOptions::network kLoopback promises that nothing of a run is reachable from another
// host. Cyclone DDS 0.10 sends from the configured interface (General/Interfaces, 127.0.0.1)
// but binds every unicast receive socket to INADDR_ANY whatever the configuration
// (ddsi_udp_create_conn: bind_to_any for DDSI_TRAN_QOS_RECV_UC), so another host could still
// reach its discovery and data ports.
//
// How: loopback_bind.cpp defines bind() in every program that uses the Cyclone DDS adapter
// (cyclone_bus.cpp calls loopback_bind_in_use(), which links it in; the dynamic linker resolves
// libddsc's call to it before libc's, as thread_id_cache.h does for syscall()). On a thread
// inside a LoopbackBindScope that is on, an AF_INET bind to 0.0.0.0 binds to 127.0.0.1 instead
// (same port); every other bind, on any thread, goes to libc's bind() unchanged. The adapter
// holds the scope while it creates a loopback domain, which is where Cyclone opens the domain's
// sockets (ManySocketsMode none: a participant opens none of its own).
namespace farm::transport::detail {

class LoopbackBindScope {
 public:
  explicit LoopbackBindScope(bool on);
  ~LoopbackBindScope();
  LoopbackBindScope(const LoopbackBindScope&) = delete;
  LoopbackBindScope& operator=(const LoopbackBindScope&) = delete;

 private:
  bool previous_;
};

// True if bind() resolves to this file's in this process (the executable exports it).
bool loopback_bind_in_use();

}  // namespace farm::transport::detail
