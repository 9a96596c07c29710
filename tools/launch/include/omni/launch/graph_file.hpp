#ifndef OMNI_LAUNCH_GRAPH_FILE_HPP
#define OMNI_LAUNCH_GRAPH_FILE_HPP

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// A graph file that cannot be used; the message names the file and the field
// ("sim.yaml: services[1].restart: expected ...").
class GraphFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Looks a variable up for ${NAME} and ${NAME:-default} in the file's strings.
using EnvLookup = std::function<std::optional<std::string>(const std::string&)>;
EnvLookup process_env();

GraphSpec load_graph_file(const std::string& path, const EnvLookup& env = process_env());
GraphSpec parse_graph(const std::string& yaml_text, const std::string& origin,
                      const EnvLookup& env = process_env());

// Expands ${NAME} and ${NAME:-default}; "$$" is a literal '$'. Throws
// GraphFileError naming `field` for an unset variable without a default.
std::string expand_variables(const std::string& text, const std::string& field,
                             const EnvLookup& env);

}  // namespace omni::launch

#endif
