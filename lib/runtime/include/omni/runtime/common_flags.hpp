#ifndef OMNI_RUNTIME_COMMON_FLAGS_HPP
#define OMNI_RUNTIME_COMMON_FLAGS_HPP

#include <CLI/CLI.hpp>
#include <string>

#include "omni/bus/options.hpp"

namespace omni::runtime {

// The flags every process takes. Each defaults to its environment variable
// (OMNI_DDS, OMNI_DOMAIN, OMNI_QOS_PROFILE, OMNI_LOG_LEVEL), so a launcher can
// set a whole graph with the environment and a user can override one process.
struct CommonFlags {
  std::string dds;
  int domain = -1;
  std::string qos_profile;
  std::string log_level;
};

void add_common_flags(CLI::App& app, CommonFlags& flags);

// Flags over environment over defaults. Throws CLI::ValidationError naming
// the flag (or the variable) whose value is not understood.
bus::NodeOptions resolve_node_options(const CommonFlags& flags);

// CLI::Range for a real-valued flag that also refuses NaN, which compares false with both bounds
// and so passes CLI::Range, to become a deadline or a period.
CLI::Validator finite_range(double min, double max);

}  // namespace omni::runtime

#endif
