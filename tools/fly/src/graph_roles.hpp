#ifndef OMNI_FLY_GRAPH_ROLES_HPP
#define OMNI_FLY_GRAPH_ROLES_HPP

#include <string>
#include <utility>
#include <vector>

#include "omni/launch/graph_spec.hpp"

namespace omni::fly {

// Which services of a graph play the HAL (its health and arm ack are awaited) and the
// simulated vehicle (it takes the lockstep, seed and scenario flags). hal-sim is both; a graph
// with hal-px4 flies the PX4 emulator (deploy/graphs/px4-emulated.yaml). Names already set in
// `hal` / `physics` are kept.
void resolve_hal_roles(const launch::GraphSpec& graph, std::string& hal, std::string& physics);

// The backends the graph's services will run on, as omni-launch chooses them: `dds_flag` when
// given (it replaces every service's own), else OMNI_DDS, else the file's, service by service.
// What they did run on is what their health says (backend_label); this is for before that.
struct GraphBackends {
  std::string node;  // omni-fly's own node joins on it: the services' one backend, or the graph's
  std::vector<std::pair<std::string, std::string>> by_service;  // in file order
};
GraphBackends graph_backends(launch::GraphSpec graph, const std::string& dds_flag);

// The value of a `--dds X` or `--dds=X` among omni-launch's own arguments, or "".
std::string dds_in_launch_args(const std::vector<std::string>& args);

// The report's `dds`: the one backend every service ran on, or "mixed".
std::string backend_label(const std::vector<std::pair<std::string, std::string>>& by_service);

}  // namespace omni::fly

#endif
