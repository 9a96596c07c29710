#include "omni/launch/overrides.hpp"

#include <stdexcept>

#include "omni/launch/cpu_list.hpp"

namespace omni::launch {

namespace {

bool is_backend(const std::string& s) {
  return s == "fastdds" || s == "cyclonedds";
}
bool is_profile(const std::string& s) {
  return s == "realtime" || s == "lockstep";
}

}  // namespace

void apply_overrides(GraphSpec& graph, const Overrides& o, const EnvLookup& env) {
  if (!o.dds.empty()) {
    if (!is_backend(o.dds)) throw std::invalid_argument("--dds: expected fastdds or cyclonedds");
    graph.dds = o.dds;
    for (auto& s : graph.services) s.dds.clear();
  } else if (const auto e = env("OMNI_DDS"); e && !e->empty()) {
    if (!is_backend(*e)) throw std::invalid_argument("OMNI_DDS: expected fastdds or cyclonedds");
    graph.dds = *e;
  }

  if (o.domain >= 0) {
    graph.domain = o.domain;
  } else if (const auto e = env("OMNI_DOMAIN"); e && !e->empty()) {
    std::size_t used = 0;
    int d = -1;
    try {
      d = std::stoi(*e, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != e->size() || d < 0 || d > 232) {
      throw std::invalid_argument("OMNI_DOMAIN: expected a domain id 0..232, got '" + *e + "'");
    }
    graph.domain = d;
  }

  if (!o.qos_profile.empty()) {
    if (!is_profile(o.qos_profile)) {
      throw std::invalid_argument("--qos-profile: expected realtime or lockstep");
    }
    graph.qos_profile = o.qos_profile;
  } else if (const auto e = env("OMNI_QOS_PROFILE"); e && !e->empty()) {
    if (!is_profile(*e)) {
      throw std::invalid_argument("OMNI_QOS_PROFILE: expected realtime or lockstep");
    }
    graph.qos_profile = *e;
  }

  if (!o.log_level.empty()) graph.log_level = o.log_level;

  if (!o.cpus.empty()) {
    std::vector<int> cpus;
    try {
      cpus = parse_cpu_list(o.cpus);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--cpus: ") + e.what());
    }
    for (auto& s : graph.services) s.cpus = cpus;
  }

  for (const auto& a : o.extra_args) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument("--arg: expected SERVICE=ARG, got '" + a + "'");
    }
    const std::string name = a.substr(0, eq);
    bool found = false;
    for (auto& s : graph.services) {
      if (s.name == name) {
        s.args.push_back(a.substr(eq + 1));
        found = true;
      }
    }
    if (!found) throw std::invalid_argument("--arg: no service named '" + name + "' in the graph");
  }
}

}  // namespace omni::launch
