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
  for (const auto& s : graph.services)
    b.by_service.emplace_back(s.name, s.dds.empty() ? graph.dds : s.dds);
  const std::string one = backend_label(b.by_service);
  b.node = one == "mixed" || one.empty() ? graph.dds : one;
  return b;
}

std::string dds_in_launch_args(const std::vector<std::string>& args) {
  std::string dds;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--dds" && i + 1 < args.size()) dds = args[i + 1];
    if (args[i].starts_with("--dds=")) dds = args[i].substr(6);
  }
  return dds;
}

std::string backend_label(const std::vector<std::pair<std::string, std::string>>& by_service) {
  std::string label;
  for (const auto& [name, dds] : by_service) {
    if (label.empty()) label = dds;
    if (dds != label) return "mixed";
  }
  return label;
}

}  // namespace omni::fly
