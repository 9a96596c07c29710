#ifndef OMNI_LAUNCH_BINARY_SEARCH_HPP
#define OMNI_LAUNCH_BINARY_SEARCH_HPP

#include <string>
#include <vector>

#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// Where a graph's bare binary names are looked for, first match wins:
// --bin-dir entries, then OMNI_BIN_PATH (':'-separated), then the directory
// omni-launch itself is in (an installed prefix keeps them together), then
// the build tree omni-launch was built in, then PATH.
std::vector<std::string> search_dirs(const std::vector<std::string>& bin_dirs);

// A path (containing '/') is taken as it is; a bare name is searched. Throws
// std::runtime_error naming the binary and the directories tried.
std::string resolve_binary(const std::string& binary, const std::vector<std::string>& dirs);

// One graph service's binary: its path, or why it cannot be run.
struct ServiceBinary {
  std::string path;   // empty when not found
  std::string error;  // resolve_binary's message; empty when found
  bool found() const { return error.empty(); }
};

// Every service's binary, indexed as graph.services, looked up whether or not an earlier one
// was missing, so a graph with several missing binaries is told about all of them at once.
std::vector<ServiceBinary> find_service_binaries(const GraphSpec& graph,
                                                 const std::vector<std::string>& dirs);

// The same, as paths; throws std::runtime_error naming each service whose binary is missing.
std::vector<std::string> require_service_binaries(const GraphSpec& graph,
                                                  const std::vector<std::string>& dirs);

}  // namespace omni::launch

#endif
