#include "omni/launch/start_order.hpp"

#include <map>
#include <string>

#include "omni/launch/graph_file.hpp"

namespace omni::launch {

std::vector<std::size_t> start_order(const GraphSpec& graph) {
  const auto& services = graph.services;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < services.size(); ++i) index[services[i].name] = i;
  for (std::size_t i = 0; i < services.size(); ++i) {
    for (std::size_t j = 0; j < services[i].after.size(); ++j) {
      const std::string& dep = services[i].after[j];
      if (!index.contains(dep)) {
        throw GraphFileError("services[" + std::to_string(i) + "].after[" + std::to_string(j) +
                             "]: no service named '" + dep + "' in the graph");
      }
    }
  }
  std::vector<std::size_t> order;
  std::vector<bool> placed(services.size(), false);
  while (order.size() < services.size()) {
    bool progress = false;
    for (std::size_t i = 0; i < services.size(); ++i) {
      if (placed[i]) continue;
      bool ready = true;
      for (const auto& dep : services[i].after) ready = ready && placed[index.at(dep)];
      if (!ready) continue;
      placed[i] = true;
      order.push_back(i);
      progress = true;
      break;  // rescan from the top, so file order breaks ties
    }
    if (!progress) {
      std::string stuck;
      for (std::size_t i = 0; i < services.size(); ++i) {
        if (!placed[i]) stuck += (stuck.empty() ? "" : ", ") + services[i].name;
      }
      throw GraphFileError("after: dependency cycle among " + stuck);
    }
  }
  return order;
}

}  // namespace omni::launch
