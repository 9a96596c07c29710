#include "graph_roles.hpp"

#include "omni/launch/overrides.hpp"

namespace omni::fly {

void resolve_hal_roles(const launch::GraphSpec& graph, std::string& hal, std::string& physics) {
  if (hal.empty()) {
    hal = "hal-sim";
    for (const auto& s : graph.services) {
      if (s.name == "hal-px4") hal = s.name;
    }
  }
  if (physics.empty()) physics = hal == "hal-px4" ? "px4-emulator" : hal;
}

GraphBackends graph_backends(launch::GraphSpec graph, const std::string& dds_flag) {
  launch::Overrides o;
  o.dds = dds_flag;
  // Only the backend is read here: omni-fly gives the launcher its domain and profile, so their
  // variables are not the launcher's to read either.
  o.domain = 0;
  o.qos_profile = "realtime";
  launch::apply_overrides(graph, o, launch::process_env());
  GraphBackends b;
  b.graph = graph.dds;
  b.label = graph.dds;
  for (const auto& s : graph.services) {
    const std::string& dds = s.dds.empty() ? graph.dds : s.dds;
    if (dds != graph.dds) b.label = "mixed";
    b.by_service.emplace_back(s.name, dds);
  }
  return b;
}

}  // namespace omni::fly
