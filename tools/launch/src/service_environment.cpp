#include "omni/launch/service_environment.hpp"

#include <fmt/format.h>

#include "omni/launch/child_process.hpp"

namespace omni::launch {

std::map<std::string, std::string> service_environment(const GraphSpec& graph,
                                                       const ServiceSpec& service, int restarts) {
  auto env = current_environment();
  for (const auto& [k, v] : graph.env) env[k] = v;
  for (const auto& [k, v] : service.env) env[k] = v;
  env["OMNI_DDS"] = service.dds.empty() ? graph.dds : service.dds;
  env["OMNI_DOMAIN"] = std::to_string(graph.domain);
  env["OMNI_QOS_PROFILE"] = graph.qos_profile;
  if (!graph.log_level.empty()) env["OMNI_LOG_LEVEL"] = graph.log_level;
  env["OMNI_RESTART_COUNT"] = std::to_string(restarts);
  // The service ends a hung stop itself, and says where, before this is up (stop_deadline.hpp).
  env["OMNI_STOP_TIMEOUT_S"] = fmt::format("{}", service.stop_timeout_s);
  return env;
}

}  // namespace omni::launch
