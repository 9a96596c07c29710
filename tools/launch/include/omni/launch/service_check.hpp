#ifndef OMNI_LAUNCH_SERVICE_CHECK_HPP
#define OMNI_LAUNCH_SERVICE_CHECK_HPP

#include <chrono>
#include <string>
#include <vector>

#include "omni/launch/binary_search.hpp"
#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

struct ServiceCheck {
  std::string service;
  bool supported = false;  // an omni-* binary whose --help lists --check (runtime::ServiceMain)
  bool passed = false;
  std::string output;  // what it said, for a failure
};

// Asks each service of the graph to check itself, with the flags and the environment it would
// start with (`BINARY ARGS... --check`), so a bad config file or flag is found before a flight
// rather than at bring-up. Only omnirotor's binaries (omni-*) are run, first with --help to see
// whether they take --check; any other (MicroXRCEAgent, a test's `sleep`) is only looked up.
// `binaries` is find_service_binaries' answer: a service whose binary is missing fails its
// check with that error, and the others are still checked.
std::vector<ServiceCheck> check_services(const GraphSpec& graph,
                                         const std::vector<ServiceBinary>& binaries,
                                         std::chrono::milliseconds timeout_each);

}  // namespace omni::launch

#endif
