#pragma once
// DomainLease: reserves a DDS domain id on this host for as long as the object lives, so that
// concurrent runs (or concurrent tests) never share a domain and so never see each other.
//
// A reservation is an exclusive flock(2) on <dir>/farm-dds-domain-<id>.lock (dir: $TMPDIR, else
// /tmp). The kernel drops the lock when the holder exits, however it exits, so a crashed run
// never leaves a stale reservation. Only processes that use DomainLease are coordinated: a
// foreign DDS application on the same domain is not excluded, so keep the ranges below clear of
// the ids other software uses (ROS 2 defaults to 0, recommends 0..101).
//
// Ranges (all within 0..kMaxDomainId, where both vendors' port formulas fit):
//   kRunDomainFirst..kRunDomainLast    one per co-simulation run (farmsim run);
//   kTestDomainFirst..kTestDomainLast  one per test process (CTest runs tests in parallel).
#include <string>
#include <utility>

namespace farm::transport {

inline constexpr int kRunDomainFirst = 102;
inline constexpr int kRunDomainLast = 169;
inline constexpr int kTestDomainFirst = 170;
inline constexpr int kTestDomainLast = 232;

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
