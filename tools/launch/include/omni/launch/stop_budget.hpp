#ifndef OMNI_LAUNCH_STOP_BUDGET_HPP
#define OMNI_LAUNCH_STOP_BUDGET_HPP

#include <chrono>

#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// The longest omni-launch can take to stop `graph` on SIGTERM: it stops the services one at a
// time, each given its stop_timeout_s before SIGKILL, then a moment to be reaped. A parent that
// waits less and kills the launcher leaves a service that ignores SIGTERM running: each service
// has its own process group, and the launcher's death sends it only SIGTERM.
std::chrono::milliseconds stop_budget(const GraphSpec& graph);

}  // namespace omni::launch

#endif
