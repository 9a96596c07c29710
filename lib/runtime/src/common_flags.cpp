#include "omni/runtime/common_flags.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace omni::runtime {

void add_common_flags(CLI::App& app, CommonFlags& flags) {
  app.add_option("--dds", flags.dds, "DDS backend: fastdds or cyclonedds (env OMNI_DDS)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--domain", flags.domain, "DDS domain id (env OMNI_DOMAIN)")
      ->check(CLI::Range(0, bus::kMaxDomainId));
  app.add_option("--qos-profile", flags.qos_profile,
                 "QoS profile: realtime or lockstep (env OMNI_QOS_PROFILE)")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--log-level", flags.log_level,
                 "trace, debug, info, warn, error, critical or off (env OMNI_LOG_LEVEL)")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

bus::NodeOptions resolve_node_options(const CommonFlags& flags) {
  bus::NodeOptions options;
  try {
    options = bus::options_from_env();
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what());
  }
  if (!flags.dds.empty() && !bus::parse_backend(flags.dds, options.backend)) {
    throw CLI::ValidationError("--dds", "expected fastdds or cyclonedds, got " + flags.dds);
  }
  if (flags.domain >= 0) options.domain = flags.domain;
  if (!flags.qos_profile.empty() && !bus::parse_qos_profile(flags.qos_profile, options.profile)) {
    throw CLI::ValidationError("--qos-profile",
                               "expected realtime or lockstep, got " + flags.qos_profile);
  }
  return options;
}

CLI::Validator finite_range(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return fmt::format("{} is not a number", text);
        }
        if (used != text.size()) return fmt::format("{} is not a number", text);
        if (!std::isfinite(v) || v < min || v > max) {
          return fmt::format("{} is not a finite number in [{}, {}]", text, min, max);
        }
        return {};
      },
      fmt::format("FINITE in [{} - {}]", min, max));
}

}  // namespace omni::runtime
