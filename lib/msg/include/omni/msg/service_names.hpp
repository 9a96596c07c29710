#ifndef OMNI_MSG_SERVICE_NAMES_HPP
#define OMNI_MSG_SERVICE_NAMES_HPP

#include <string_view>

namespace omni::msg {

// What every HAL's service name begins with (hal-sim, hal-px4, and any --name given one): the
// responder of a command_ack says no more than the name, and omnictl tells a HAL's answer by it.
inline constexpr std::string_view kHalNamePrefix = "hal-";

}  // namespace omni::msg

#endif  // OMNI_MSG_SERVICE_NAMES_HPP
