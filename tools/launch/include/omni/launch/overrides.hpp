#ifndef OMNI_LAUNCH_OVERRIDES_HPP
#define OMNI_LAUNCH_OVERRIDES_HPP

#include <string>
#include <vector>

#include "omni/launch/graph_file.hpp"
#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// What the command line and the environment change in a graph file. Each
// setting is the flag, else its OMNI_* variable, else the file's value, as
// for every other omnirotor process.
struct Overrides {
  std::string dds;  // also replaces every service's own `dds:`
  int domain = -1;
  std::string qos_profile;
  std::string log_level;
  std::vector<std::string> extra_args;  // "SERVICE=ARG", appended to its args
  std::string cpus;                     // a CPU list for every service, replacing their own
};

// Throws std::invalid_argument naming the flag or variable at fault.
void apply_overrides(GraphSpec& graph, const Overrides& o, const EnvLookup& env);

}  // namespace omni::launch

#endif
