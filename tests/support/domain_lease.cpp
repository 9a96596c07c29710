#include "domain_lease.hpp"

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
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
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
