#ifndef OMNI_HAL_PX4_ACTUATOR_MAPPING_HPP
#define OMNI_HAL_PX4_ACTUATOR_MAPPING_HPP

#include <cstddef>
#include <cstdint>
#include <vector>

#include "omni/model/vehicle.hpp"
#include "omni/msg/actuator_command.hpp"
#include "px4_msgs/msg/ActuatorMotors.hpp"
#include "px4_msgs/msg/ActuatorServos.hpp"

namespace omni::hal_px4 {

// The vehicle file's rotors onto PX4's direct-actuator outputs.
//
// Motors: ActuatorMotors.control[motor_output] is the thrust as a fraction of
// thrust_max_n. PX4 itself turns that fraction into an ESC signal through
// THR_MDL_FAC (FunctionMotors::updateValues, PX4 src/lib/mixer_module), so the
// vehicle file's thrust_curve_factor must equal the Pixhawk's THR_MDL_FAC; the
// curve is px4_motor_signal() / thrust_fraction_from_signal() below. Battery
// sag is compensated as PX4's MC_BAT_SCALE_EN does, by multiplying the
// fraction with BatteryStatus.scale (>= 1). NaN is PX4's "stopped": every
// slot is NaN while disarmed, and unused slots always are.
//
// Servos: ActuatorServos.control[servo_output] is
//   servo_direction * (tilt + servo_trim) / half_range, clamped to -1..1,
// with half_range = max(-tilt_min, tilt_max): the servo's PWM range must be set
// on the Pixhawk to span +-half_range, and control 0 is the mechanical neutral
// PX4's own fallback flies with.
class ActuatorMapping {
 public:
  explicit ActuatorMapping(const model::VehicleSpec& vehicle);

  std::size_t rotor_count() const { return rotors_.size(); }

  // Fills every slot of both messages (timestamps are the caller's).
  // `armed` false, or a command that is not armed, gives stopped motors and
  // neutral servos.
  void map(const msg::ActuatorCommand& cmd, bool armed, double battery_scale,
           px4_msgs::msg::dds_::ActuatorMotors_& motors,
           px4_msgs::msg::dds_::ActuatorServos_& servos) const;
  void map_stopped(px4_msgs::msg::dds_::ActuatorMotors_& motors,
                   px4_msgs::msg::dds_::ActuatorServos_& servos) const;

  // Per rotor; the inverse pair is what the PX4 emulator and the feedback use.
  float motor_control(std::size_t rotor, double thrust_n, double battery_scale) const;
  float servo_control(std::size_t rotor, double tilt_rad) const;
  double thrust_from_motor_control(std::size_t rotor, float control, double battery_scale) const;
  double tilt_from_servo_control(std::size_t rotor, float control) const;
  double servo_half_range_rad(std::size_t rotor) const { return rotors_.at(rotor).half_range; }
  // Within the vehicle file's [tilt_min, tilt_max]: an actuator test beyond it is refused, as
  // hal-sim refuses it, not clamped by servo_control without a word.
  bool tilt_within_range(std::size_t rotor, double tilt_rad) const {
    const Rotor& r = rotors_.at(rotor);
    return tilt_rad >= r.tilt_min_rad - 1e-9 && tilt_rad <= r.tilt_max_rad + 1e-9;
  }
  int motor_output(std::size_t rotor) const { return rotors_.at(rotor).motor_output; }
  int servo_output(std::size_t rotor) const { return rotors_.at(rotor).servo_output; }

  // A BatteryStatus.scale usable for compensation: finite and in [1, 1.5];
  // anything else (PX4 sends -1 when unknown) gives 1.
  static double usable_battery_scale(double scale);

 private:
  struct Rotor {
    int motor_output;
    int servo_output;
    double thrust_min_n;
    double thrust_max_n;
    double tilt_min_rad;
    double tilt_max_rad;
    double trim_rad;
    int direction;
    double half_range;
  };
  std::vector<Rotor> rotors_;
};

// PX4's thrust model (THR_MDL_FAC = f): thrust fraction = f u^2 + (1 - f) u
// for ESC signal u in 0..1. px4_motor_signal is the inverse PX4 applies to a
// control value; thrust_fraction_from_signal is the motor's response.
double px4_motor_signal(double thrust_fraction, double thr_mdl_fac);
double thrust_fraction_from_signal(double signal, double thr_mdl_fac);

}  // namespace omni::hal_px4

#endif
