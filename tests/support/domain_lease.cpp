#include "domain_lease.hpp"

#include <errno.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace omni::test {

namespace {
// Domain 0 is the user's default; keep tests off it.
constexpr int kFirstDomain = 100;
constexpr int kLastDomain = 230;
}  // namespace

DomainLease::DomainLease() {
  for (int id = kFirstDomain; id <= kLastDomain; ++id) {
    const std::string path = "/tmp/omnirotor-test-domain-" + std::to_string(id) + ".lock";
    // flock needs only a read-only descriptor, and opening without O_CREAT is what lets one user
    // lock a file another made (root's, after a `sudo make test`): with O_CREAT, Linux's
    // fs.protected_regular refuses another user's file in /tmp whatever its mode.
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT) fd = ::open(path.c_str(), O_CREAT | O_RDONLY | O_CLOEXEC, 0644);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error("no free DDS test domain in [100, 230]");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) ::close(fd_);
}

int test_domain() {
  static DomainLease lease;
  return lease.id();
}

}  // namespace omni::test
