#pragma once
// DomainLease: reserves a DDS domain id on this host for as long as the object lives, so that
// concurrent runs (or concurrent tests) never share a domain and so never see each other.
//
// A reservation is an exclusive flock(2) on <dir>/farm-dds-domain-<id>.lock (dir: $TMPDIR, else
// /tmp). The kernel drops the lock when the holder exits, however it exits, so a crashed run
// never leaves a stale reservation. Only processes that use DomainLease are coordinated: a
// foreign DDS application on the same domain is not excluded (it would see our participants,
// and we its; the topics and partitions keep the data apart).
//
// Ranges:
//   kRunDomainFirst..kRunDomainLast    one per co-simulation run (farmsim run);
//   kTestDomainFirst..kTestDomainLast  one per test process (CTest runs tests in parallel).
// Both lie in 1..kLastDomainBelowEphemeralPorts: every port of their RTPS blocks (7400 + 250 d,
// 250 ports) is below Linux's ephemeral range (32768-60999, net.ipv4.ip_local_port_range), the
// ports the kernel hands out to sockets bound to port 0. Fast DDS binds its sending socket so in
// every participant. With the run domains at 102..169, as before, such a socket could take the
// well-known port of a participant started after it (at 100 turbines, about 100 such sockets
// against the 210 ports of the run's block): a Cyclone participant then fails to start (as it
// did with Cyclone's own such sockets), a Fast one moves to other ports. ROS 2 keeps
// its domain ids to 0..101 for the same reason. Domain 0, the vendors' and ROS 2's default, is
// left out.
#include <string>
#include <utility>

namespace farm::transport {

// The highest domain id whose whole port block lies below 32768.
inline constexpr int kLastDomainBelowEphemeralPorts = (32768 - 7400 - 250) / 250;
inline constexpr int kRunDomainFirst = 30;
inline constexpr int kRunDomainLast = 69;
inline constexpr int kTestDomainFirst = 70;
inline constexpr int kTestDomainLast = kLastDomainBelowEphemeralPorts;

class DomainLease {
 public:
  // Reserves the first free id of [first, last], trying them in turn from `hint` (wrapped into
  // the range; e.g. the pid, so that concurrent callers rarely contend). Throws
  // std::runtime_error when every id is taken or the lock files cannot be created, and
  // std::invalid_argument for an empty range or one outside 0..kMaxDomainId.
  static DomainLease acquire(int first, int last, long hint = 0);

  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  ~DomainLease();

  int id() const { return id_; }
  const std::string& lock_path() const { return path_; }

 private:
  DomainLease(int id, int fd, std::string path) : id_(id), fd_(fd), path_(std::move(path)) {}
  void release() noexcept;

  int id_ = -1;
  int fd_ = -1;
  std::string path_;
};

}  // namespace farm::transport
