#ifndef OMNI_MSG_COMMAND_CHECK_HPP
#define OMNI_MSG_COMMAND_CHECK_HPP

#include <cmath>
#include <cstdint>

#include "omni/msg/command.hpp"

namespace omni::msg {

// CMD_ACTUATOR_TEST's longest run (param[3], s): PX4 caps its own test there
// (Commander::handleCommandActuatorTest), and every HAL (read_actuator_test) and omnictl hold to
// the same.
inline constexpr double kActuatorTestMaxDurationS = 3.0;

inline bool known_command_kind(std::uint8_t kind) {
  return kind >= CMD_ARM && kind <= CMD_SIM_RUN_UNTIL;
}

// No command kind gives meaning to a NaN or an infinity.
inline bool finite_parameters(const Command& cmd) {
  for (double p : cmd.param)
    if (!std::isfinite(p)) return false;
  return true;
}

// Why a command is unusable as a message, whatever it asks, or nullptr. Every service that takes
// commands holds them to this before it judges what they ask.
inline const char* command_defect(const Command& cmd) {
  if (!known_command_kind(cmd.kind)) return "unknown command kind";
  if (!finite_parameters(cmd)) return "a parameter is not finite";
  return nullptr;
}

}  // namespace omni::msg

#endif  // OMNI_MSG_COMMAND_CHECK_HPP
