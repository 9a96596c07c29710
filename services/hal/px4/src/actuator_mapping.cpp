#include "omni/hal_px4/actuator_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace omni::hal_px4 {

namespace {
constexpr float kStopped = std::numeric_limits<float>::quiet_NaN();
}

ActuatorMapping::ActuatorMapping(const model::VehicleSpec& vehicle) {
  for (std::size_t i = 0; i < vehicle.rotors.size(); ++i) {
    const auto& r = vehicle.rotors[i];
    if (r.motor_output < 0 || r.motor_output >= model::kPx4MotorOutputs || r.servo_output < 0 ||
        r.servo_output >= model::kPx4ServoOutputs) {
      throw std::invalid_argument("rotor " + std::to_string(i + 1) +
                                  ": motor_output/servo_output outside PX4's outputs");
    }
    const double half = std::max(-r.tilt_min_rad, r.tilt_max_rad);
    if (!(half > 0.0)) {
      throw std::invalid_argument("rotor " + std::to_string(i + 1) +
                                  ": tilt range is empty, a servo cannot be mapped");
    }
    rotors_.push_back({r.motor_output, r.servo_output, r.thrust_min_n, r.thrust_max_n,
                       r.tilt_min_rad, r.tilt_max_rad, r.servo_trim_rad, r.servo_direction, half});
  }
}

double ActuatorMapping::usable_battery_scale(double scale) {
  return (std::isfinite(scale) && scale >= 1.0 && scale <= 1.5) ? scale : 1.0;
}

float ActuatorMapping::motor_control(std::size_t rotor, double thrust_n,
                                     double battery_scale) const {
  const Rotor& r = rotors_.at(rotor);
  if (!std::isfinite(thrust_n)) return kStopped;
  const double t = std::clamp(thrust_n, r.thrust_min_n, r.thrust_max_n);
  const double fraction = t / r.thrust_max_n * usable_battery_scale(battery_scale);
  return static_cast<float>(std::clamp(fraction, 0.0, 1.0));
}

float ActuatorMapping::servo_control(std::size_t rotor, double tilt_rad) const {
  const Rotor& r = rotors_.at(rotor);
  const double tilt =
      std::isfinite(tilt_rad) ? std::clamp(tilt_rad, r.tilt_min_rad, r.tilt_max_rad) : 0.0;
  const double c = r.direction * (tilt + r.trim_rad) / r.half_range;
  return static_cast<float>(std::clamp(c, -1.0, 1.0));
}

double ActuatorMapping::thrust_from_motor_control(std::size_t rotor, float control,
                                                  double battery_scale) const {
  const Rotor& r = rotors_.at(rotor);
  if (!std::isfinite(control)) return 0.0;
  return std::clamp(static_cast<double>(control), 0.0, 1.0) * r.thrust_max_n /
         usable_battery_scale(battery_scale);
}

double ActuatorMapping::tilt_from_servo_control(std::size_t rotor, float control) const {
  const Rotor& r = rotors_.at(rotor);
  if (!std::isfinite(control)) return 0.0;
  return std::clamp(static_cast<double>(control), -1.0, 1.0) * r.half_range / r.direction -
         r.trim_rad;
}

void ActuatorMapping::map_stopped(px4_msgs::msg::dds_::ActuatorMotors_& motors,
                                  px4_msgs::msg::dds_::ActuatorServos_& servos) const {
  motors.control.fill(kStopped);
  servos.control.fill(kStopped);  // PX4 holds an unused servo at its disarmed value
  for (std::size_t i = 0; i < rotors_.size(); ++i) {
    servos.control[rotors_[i].servo_output] = servo_control(i, 0.0);
  }
  motors.reversible_flags = 0;
}

void ActuatorMapping::map(const msg::ActuatorCommand& cmd, bool armed, double battery_scale,
                          px4_msgs::msg::dds_::ActuatorMotors_& motors,
                          px4_msgs::msg::dds_::ActuatorServos_& servos) const {
  map_stopped(motors, servos);
  if (!armed || !cmd.armed || cmd.rotor_count != rotors_.size()) return;
  for (std::size_t i = 0; i < rotors_.size(); ++i) {
    motors.control[rotors_[i].motor_output] = motor_control(i, cmd.thrust_n[i], battery_scale);
    servos.control[rotors_[i].servo_output] = servo_control(i, cmd.tilt_rad[i]);
  }
}

double px4_motor_signal(double fraction, double f) {
  if (!std::isfinite(fraction)) return fraction;
  fraction = std::clamp(fraction, 0.0, 1.0);
  if (f <= 0.0) return fraction;
  // f u^2 + (1 - f) u - fraction = 0, the positive root.
  const double b = 1.0 - f;
  return (-b + std::sqrt(b * b + 4.0 * f * fraction)) / (2.0 * f);
}

double thrust_fraction_from_signal(double u, double f) {
  u = std::clamp(u, 0.0, 1.0);
  return f * u * u + (1.0 - f) * u;
}

}  // namespace omni::hal_px4
