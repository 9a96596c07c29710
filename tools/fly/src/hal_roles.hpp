#ifndef OMNI_FLY_HAL_ROLES_HPP
#define OMNI_FLY_HAL_ROLES_HPP

#include <string>

namespace omni::fly {

// Which services of a graph play the HAL (its health and arm ack are awaited) and the
// simulated vehicle (it takes the lockstep, seed and scenario flags). hal-sim is both; a graph
// with hal-px4 flies the PX4 emulator (deploy/graphs/px4-emulated.yaml). Names already set in
// `hal` / `physics` are kept; throws when the graph file cannot be read.
void resolve_hal_roles(const std::string& graph_file, std::string& hal, std::string& physics);

}  // namespace omni::fly

#endif
