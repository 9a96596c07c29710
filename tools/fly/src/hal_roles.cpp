#include "hal_roles.hpp"

#include "omni/launch/graph_file.hpp"

namespace omni::fly {

void resolve_hal_roles(const std::string& graph_file, std::string& hal, std::string& physics) {
  if (hal.empty()) {
    hal = "hal-sim";
    for (const auto& s : launch::load_graph_file(graph_file).services) {
      if (s.name == "hal-px4") hal = s.name;
    }
  }
  if (physics.empty()) physics = hal == "hal-px4" ? "px4-emulator" : hal;
}

}  // namespace omni::fly
