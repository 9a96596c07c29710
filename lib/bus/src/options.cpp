#include <charconv>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "omni/bus/options.hpp"

namespace omni::bus {

std::string_view to_string(Backend backend) {
  return backend == Backend::kCycloneDds ? "cyclonedds" : "fastdds";
}

bool parse_backend(std::string_view text, Backend& out) {
  if (text == "fastdds") {
    out = Backend::kFastDds;
  } else if (text == "cyclonedds") {
    out = Backend::kCycloneDds;
  } else {
    return false;
  }
  return true;
}

std::string_view to_string(QosProfile profile) {
  return profile == QosProfile::kLockstep ? "lockstep" : "realtime";
}

bool parse_qos_profile(std::string_view text, QosProfile& out) {
  if (text == "realtime") {
    out = QosProfile::kRealtime;
  } else if (text == "lockstep") {
    out = QosProfile::kLockstep;
  } else {
    return false;
  }
  return true;
}

NodeOptions options_from_env() {
  NodeOptions options;
  if (const char* dds = std::getenv("OMNI_DDS"); dds && *dds) {
    if (!parse_backend(dds, options.backend)) {
      throw std::invalid_argument(std::string("OMNI_DDS: expected fastdds or cyclonedds, got '") +
                                  dds + "'");
    }
  }
  if (const char* domain = std::getenv("OMNI_DOMAIN"); domain && *domain) {
    const std::string_view text(domain);
    int value = -1;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || end != text.data() + text.size() || value < 0 ||
        value > kMaxDomainId) {
      throw std::invalid_argument("OMNI_DOMAIN: expected an integer in [0, " +
                                  std::to_string(kMaxDomainId) + "], got '" + domain + "'");
    }
    options.domain = value;
  }
  if (const char* profile = std::getenv("OMNI_QOS_PROFILE"); profile && *profile) {
    if (!parse_qos_profile(profile, options.profile)) {
      throw std::invalid_argument(
          std::string("OMNI_QOS_PROFILE: expected realtime or lockstep, got '") + profile + "'");
    }
  }
  return options;
}

}  // namespace omni::bus
