#include "omni/hal_sim/actuator_test.hpp"

#include <fmt/format.h>
#include <cmath>
#include <limits>

#include "omni/msg/command_check.hpp"

namespace omni::hal_sim {

std::optional<ActuatorTestRequest> read_actuator_test(const msg::Command& cmd,
                                                      std::size_t rotor_count,
                                                      std::string& reason) {
  const double index = cmd.param[0];
  const double value = cmd.param[1];
  const double kind = cmd.param[2];
  const double duration = cmd.param[3];
  const auto refuse = [&](std::string why) -> std::optional<ActuatorTestRequest> {
    reason = std::move(why);
    return std::nullopt;
  };
  if (!std::isfinite(index) || index < 0 || index != std::floor(index) ||
      index >= static_cast<double>(rotor_count)) {
    return refuse(fmt::format("no rotor {} in the vehicle file", index));
  }
  if (kind != 0.0 && kind != 1.0) return refuse("kind must be 0 (motor) or 1 (servo)");
  if (!std::isfinite(duration) || duration <= 0.0 || duration > msg::kActuatorTestMaxDurationS) {
    return refuse(fmt::format("duration must be in (0, {}] s", msg::kActuatorTestMaxDurationS));
  }
  if (kind == 0.0 && !(std::isfinite(value) && value >= 0.0 && value <= 1.0)) {
    return refuse("motor value must be a thrust fraction in 0..1");
  }
  if (!std::isfinite(value)) return refuse("tilt beyond the servo range of the vehicle file");
  return ActuatorTestRequest{static_cast<std::size_t>(index), kind == 1.0, value, duration};
}

std::uint8_t ActuatorTest::start(const msg::Command& cmd, double now_s, std::string& reason) {
  const auto request = read_actuator_test(cmd, vehicle_.rotors.size(), reason);
  if (!request) {
    ++bad_requests_;
    return msg::ACK_REJECTED;
  }
  if (active_) {
    reason = "an actuator test is still running";
    return msg::ACK_REJECTED;
  }
  const model::RotorSpec& r = vehicle_.rotors[request->rotor];
  if (request->servo &&
      !(request->value >= r.tilt_min_rad - 1e-9 && request->value <= r.tilt_max_rad + 1e-9)) {
    ++bad_requests_;
    reason = "tilt beyond the servo range of the vehicle file";
    return msg::ACK_REJECTED;
  }
  active_ = true;
  servo_ = request->servo;
  rotor_ = static_cast<int>(request->rotor);
  value_ = request->value;
  end_s_ = now_s + request->duration_s;
  reason = servo_ ? fmt::format("servo {} at {:.1f} deg for {:g} s, props off", rotor_,
                                value_ * 180.0 / M_PI, request->duration_s)
                  : fmt::format("motor {} at {:.2f} of thrust_max for {:g} s, props off", rotor_,
                                value_, request->duration_s);
  return msg::ACK_ACCEPTED;
}

bool ActuatorTest::expire(double now_s) {
  if (!active_ || now_s + 1e-12 < end_s_) return false;
  active_ = false;
  return true;
}

void ActuatorTest::command(model::ActuatorCommand& out) const {
  // NaN is a stopped motor in the actuator model even when the command is armed, so only the
  // tested motor runs; armed only for a motor test, as a servo test must not spin anything.
  out.thrust_n.setConstant(std::numeric_limits<double>::quiet_NaN());
  out.tilt_rad.setZero();
  out.armed = !servo_;
  const auto i = static_cast<std::size_t>(rotor_);
  if (servo_) {
    out.tilt_rad[rotor_] = value_;
  } else {
    out.thrust_n[rotor_] = value_ * vehicle_.rotors[i].thrust_max_n;
  }
}

}  // namespace omni::hal_sim
