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

// The backends the graph's services run on, as omni-launch will choose them: `dds_flag` when
// given (it replaces every service's own), else OMNI_DDS, else the file's, service by service.
struct GraphBackends {
  std::string graph;  // the graph's own backend: omni-fly's node joins on it
  std::string label;  // for the report: that backend, or "mixed" when the services differ
  std::vector<std::pair<std::string, std::string>> by_service;  // in file order
};
GraphBackends graph_backends(launch::GraphSpec graph, const std::string& dds_flag);

}  // namespace omni::fly

#endif
