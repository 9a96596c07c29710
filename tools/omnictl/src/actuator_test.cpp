#include "omni/ctl/actuator_test.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace omni::ctl {

CommandRequest make_actuator_test(const ActuatorTestArgs& a, const std::string& hal,
                                  std::uint64_t command_id) {
  if (!a.props_off) {
    throw std::invalid_argument(
        "actuator-test spins motors and moves servos: remove the propellers and pass --props-off");
  }
  if (a.args.size() != 3) throw std::invalid_argument("expected: motor|servo INDEX VALUE");
  const std::string& kind = a.args[0];
  if (kind != "motor" && kind != "servo") {
    throw std::invalid_argument("kind '" + kind + "' is neither motor nor servo");
  }
  const double index = parse_number(a.args[1], "INDEX");
  if (index < 0 || index != std::floor(index) || index > 31) {
    throw std::invalid_argument("INDEX must be a rotor index of the vehicle file (0, 1, ...)");
  }
  double value = parse_number(a.args[2], "VALUE");
  if (kind == "motor") {
    if (value < 0.0 || value > 1.0) {
      throw std::invalid_argument("a motor VALUE is a thrust fraction in 0..1");
    }
  } else {
    if (std::abs(value) > 90.0) throw std::invalid_argument("a servo VALUE is a tilt in degrees");
    value *= std::numbers::pi / 180.0;
  }
  if (!(a.duration_s > 0.0 && a.duration_s <= msg::kActuatorTestMaxDurationS)) {
    throw std::invalid_argument(
        fmt::format("--duration must be in (0, {}] s", msg::kActuatorTestMaxDurationS));
  }
  CommandRequest r;
  r.primary = hal;
  r.command.command_id = command_id;
  r.command.sender.assign("omnictl");
  r.command.target.assign(hal);
  r.command.kind = msg::CMD_ACTUATOR_TEST;
  r.command.param[0] = index;
  r.command.param[1] = value;
  r.command.param[2] = kind == "motor" ? 0.0 : 1.0;
  r.command.param[3] = a.duration_s;
  return r;
}

std::string hal_name(const msg::HalStatus& status) {
  return status.hal_kind == msg::HAL_PX4 ? "hal-px4" : "hal-sim";
}

bool may_be_hal(const msg::HalStatus& status, const std::string& name) {
  if (name.empty() || name == hal_name(status)) return true;
  if (name.starts_with("hal-px4")) return status.hal_kind == msg::HAL_PX4;
  if (name.starts_with("hal-sim")) return status.hal_kind == msg::HAL_SIM;
  return true;
}

std::optional<std::string> actuator_test_refusal(const msg::HalStatus& status) {
  if (status.armed) return hal_name(status) + " is armed for flight: land and disarm first";
  if (!status.ready) return hal_name(status) + " is not ready";
  return std::nullopt;
}

}  // namespace omni::ctl
