#ifndef OMNI_MSG_SERVICE_NAMES_HPP
#define OMNI_MSG_SERVICE_NAMES_HPP

#include <string>
#include <string_view>

namespace omni::msg {

// What every HAL's service name begins with (hal-sim, hal-px4, and any --name given one): the
// responder of a command_ack says no more than the name, and omnictl tells a HAL's answer by it.
inline constexpr std::string_view kHalNamePrefix = "hal-";

// Empty when `name` can be a HAL's (the prefix and more); else why not, for a flag's check.
inline std::string hal_name_problem(std::string_view name) {
  if (name.starts_with(kHalNamePrefix) && name.size() > kHalNamePrefix.size()) return {};
  return "a HAL's name begins with '" + std::string(kHalNamePrefix) +
         "' (omnictl knows a HAL's answers by it): " + std::string(name);
}

}  // namespace omni::msg

#endif  // OMNI_MSG_SERVICE_NAMES_HPP
