#ifndef OMNI_LAUNCH_CPU_LIST_HPP
#define OMNI_LAUNCH_CPU_LIST_HPP

#include <string>
#include <vector>

#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// A CPU list as taskset -c, cpuset and systemd's CPUAffinity= write it: "1", "0,2", "2-3,6".
// Returns the CPUs ascending, without repeats. Throws std::invalid_argument saying what is
// wrong (the caller names the field).
std::vector<int> parse_cpu_list(const std::string& text);

std::string format_cpu_list(const std::vector<int>& cpus);

// The CPUs this process may run on: a service can only be pinned inside them.
std::vector<int> allowed_cpus();

// Throws std::invalid_argument naming the service whose `cpus` lies outside `allowed`.
void check_cpus(const GraphSpec& graph, const std::vector<int>& allowed);

}  // namespace omni::launch

#endif
