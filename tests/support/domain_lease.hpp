#ifndef OMNI_TESTS_SUPPORT_DOMAIN_LEASE_HPP
#define OMNI_TESTS_SUPPORT_DOMAIN_LEASE_HPP

namespace omni::test {

// A DDS domain id that no other running test holds. ctest runs tests in
// parallel processes; each takes an flock on a per-domain file for as long as
// it lives, so two tests never share a domain and never see each other's
// traffic. The lock dies with the process, whatever way it ends.
class DomainLease {
 public:
  DomainLease();
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int id() const { return id_; }

 private:
  int id_ = -1;
  int fd_ = -1;
};

// One lease per test process, taken on first use.
int test_domain();

}  // namespace omni::test

#endif
