#ifndef OMNI_CTL_ACTUATOR_TEST_HPP
#define OMNI_CTL_ACTUATOR_TEST_HPP

// omnictl actuator-test: props-off bring-up in the style of PX4's actuator test (QGroundControl
// "Actuators" page, MAV_CMD_ACTUATOR_TEST): one motor or one servo of the vehicle file, one
// value, for a few seconds, with the vehicle disarmed. With it the motor order, the servo
// direction and the servo trim are checked against the vehicle file before the first flight.
//
//   omnictl actuator-test --props-off motor INDEX FRACTION [--duration S] [--hal NAME]
//   omnictl actuator-test --props-off servo INDEX TILT_DEG [--duration S] [--hal NAME]
//
// On the wire: CMD_ACTUATOR_TEST to the HAL by name, param[0] the rotor index of the vehicle
// file, param[1] the value (motor: thrust fraction 0..1; servo: tilt in rad), param[2] the kind
// (0 motor, 1 servo), param[3] the duration in s. The HAL maps it through the same vehicle-file
// mapping as flight (hal-px4: PX4's VEHICLE_CMD_ACTUATOR_TEST on the motor's or servo's output
// function) and refuses it armed; omnictl refuses before sending when the HAL says armed.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omni/ctl/command_verbs.hpp"
#include "omni/msg/command.hpp"
#include "omni/msg/command_check.hpp"
#include "omni/msg/health.hpp"

namespace omni::ctl {

struct ActuatorTestArgs {
  bool props_off = false;
  std::vector<std::string> args;  // motor|servo INDEX VALUE
  double duration_s = 1.0;
  std::string hal;  // empty: the HAL heard on hal_status
};

// The command for the HAL named `hal`; throws std::invalid_argument with a message for the user
// (no --props-off, unknown kind, index or value not a number or out of range).
CommandRequest make_actuator_test(const ActuatorTestArgs& a, const std::string& hal,
                                  std::uint64_t command_id);

// The HAL's service name from its status: hal-sim or hal-px4.
std::string hal_name(const msg::HalStatus& status);
// Whether `status` may be the HAL `--hal name` asks for. hal_status carries no name, only the
// kind, so a HAL renamed with --name ("hal-px4-left") is matched by the kind its name begins
// with, and one whose name says no kind by any status: the HAL judges the test itself again.
bool may_be_hal(const msg::HalStatus& status, const std::string& name);

// Why the test must not run given the HAL's last status, or nullopt.
std::optional<std::string> actuator_test_refusal(const msg::HalStatus& status);

}  // namespace omni::ctl

#endif
