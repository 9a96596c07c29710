#ifndef OMNI_LAUNCH_SERVICE_ENVIRONMENT_HPP
#define OMNI_LAUNCH_SERVICE_ENVIRONMENT_HPP

#include <map>
#include <string>

#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// The complete environment a service of the graph starts with: the launcher's own, then the
// graph's env, then the service's, and last the graph's bus settings, so they reach every
// process whatever a service's env says (a mixed graph sets a service's `dds:` instead).
std::map<std::string, std::string> service_environment(const GraphSpec& graph,
                                                       const ServiceSpec& service, int restarts);

}  // namespace omni::launch

#endif
