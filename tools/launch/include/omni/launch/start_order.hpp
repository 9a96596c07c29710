#ifndef OMNI_LAUNCH_START_ORDER_HPP
#define OMNI_LAUNCH_START_ORDER_HPP

#include <cstddef>
#include <vector>

#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// Indices into graph.services such that every service comes after the ones
// it names in `after`; ties keep file order, so the order is predictable.
// Throws GraphFileError on an unknown name or a cycle, naming the services.
std::vector<std::size_t> start_order(const GraphSpec& graph);

}  // namespace omni::launch

#endif
