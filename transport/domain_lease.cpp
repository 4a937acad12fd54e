#include "transport/domain_lease.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "transport/bus.h"

namespace farm::transport {
namespace {

std::string lock_dir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = (tmp != nullptr && *tmp != '\0') ? tmp : "/tmp";
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir;
}

}  // namespace

DomainLease DomainLease::acquire(int first, int last, long hint) {
  if (first < 0 || last > kMaxDomainId || first > last) {
    throw std::invalid_argument("DomainLease: range " + std::to_string(first) + ".." +
                                std::to_string(last) + " is not within 0.." +
                                std::to_string(kMaxDomainId));
  }
  const long n = last - first + 1;
  const long start = ((hint % n) + n) % n;
  const std::string dir = lock_dir();
  std::string last_error;
  for (long k = 0; k < n; ++k) {
    const int id = first + static_cast<int>((start + k) % n);
    std::string path = dir + "/farm-dds-domain-" + std::to_string(id) + ".lock";
    // Read-only is enough for flock, and works on a file another user created.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
      last_error = path + ": " + std::strerror(errno);
      continue;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return DomainLease(id, fd, std::move(path));
    if (errno != EWOULDBLOCK) last_error = path + ": " + std::strerror(errno);
    ::close(fd);
  }
  throw std::runtime_error("DomainLease: no free DDS domain id in " + std::to_string(first) + ".." +
                           std::to_string(last) +
                           (last_error.empty() ? std::string(" (all in use)") : ": " + last_error));
}

DomainLease::DomainLease(DomainLease&& other) noexcept
    : id_(std::exchange(other.id_, -1)),
      fd_(std::exchange(other.fd_, -1)),
      path_(std::move(other.path_)) {}

DomainLease& DomainLease::operator=(DomainLease&& other) noexcept {
  if (this != &other) {
    release();
    id_ = std::exchange(other.id_, -1);
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

DomainLease::~DomainLease() {
  release();
}

void DomainLease::release() noexcept {
  if (fd_ >= 0) ::close(fd_);  // drops the lock; the empty file stays for the next user
  fd_ = -1;
}

}  // namespace farm::transport
