#ifndef OMNI_TEST_STAND_IN_NODE_HPP
#define OMNI_TEST_STAND_IN_NODE_HPP

#include <stdexcept>
#include <string>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/options.hpp"

namespace omni::test {

// This test's domain, on the backend named (the default one for an empty name).
inline bus::NodeOptions test_node_options(const std::string& backend = {}) {
  bus::NodeOptions o;
  o.domain = test_domain();
  if (!backend.empty() && !bus::parse_backend(backend, o.backend)) {
    throw std::invalid_argument("backend " + backend);
  }
  return o;
}

// A test node standing in for the rest of a lockstep graph around one service process: this
// test's domain, the lockstep profile, and readers that take what the writers offer. The
// service's writers may match after this side has seen the match, so its first samples would
// otherwise be lost to discovery; and the stand-in reads the hops reliably, as a recorder does,
// while the service reads what the stand-in writes best effort.
inline bus::NodeOptions stand_in_options(const std::string& backend) {
  bus::NodeOptions o = test_node_options(backend);
  o.profile = bus::QosProfile::kLockstep;
  o.late_joiner_history = true;
  return o;
}

// The command line of the one service process the stand-in surrounds: same domain and backend,
// the lockstep profile.
inline std::vector<std::string> lockstep_service(const std::string& binary,
                                                 const std::string& backend) {
  return {binary,          "--domain", std::to_string(test_domain()), "--dds", backend,
          "--qos-profile", "lockstep"};
}

}  // namespace omni::test

#endif  // OMNI_TEST_STAND_IN_NODE_HPP
