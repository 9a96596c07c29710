#pragma once

// Per-rotor actuator dynamics: the motor (thrust) and the tilt servo, from commanded thrust and
// tilt to what the rotor actually produces.
//
// Method, per rotor and step dt, with the command held over the step:
// - Motor: a first-order lag on thrust (not on speed; the vehicle file's motor_tau_* are
//   thrust time constants), with motor_tau_up_s while the thrust rises and motor_tau_down_s
//   while it falls, discretised exactly for a constant target:
//   T <- T + (T_target - T)(1 - exp(-dt / tau)). Armed, the target is the command clamped to
//   [thrust_min_n, thrust_max_n] (a running motor cannot go below idle); disarmed, or for a
//   non-finite command, the target is 0 and the motor spins down with motor_tau_down_s.
// - Speed: Omega = sqrt(T / k_T), reported only.
// - Servo: the command is clamped to [tilt_min_rad, tilt_max_rad] (a non-finite command holds
//   the current angle), then followed through an optional first-order lag servo_tau_s
//   (0 = none) whose per-step change is limited to servo_rate_max_rad_s * dt. With no lag the
//   servo slews at the rate limit and lands on the target exactly.
// - Tilt thrust loss: the thrust along the rotor axis is
//   T_eff = T max(0, 1 - tilt_thrust_loss_per_rad |beta|), switchable off by the options.
//
// Limits: no motor speed limit besides thrust_max_n, no battery sag, no servo backlash, load
// dependence, overshoot or the yaw oscillation the paper saw; the lag target switches up/down
// per step, so a command that crosses the actual thrust mid-step is resolved at step ends.
// Storage is allocated in the constructor; step() allocates nothing.

#include <Eigen/Core>
#include <vector>

#include "omni/model/vehicle.hpp"

namespace omni::model {

struct ActuatorCommand {
  Eigen::VectorXd thrust_n;  // one entry a rotor, file order
  Eigen::VectorXd tilt_rad;
  bool armed = false;

  ActuatorCommand() = default;
  explicit ActuatorCommand(int rotor_count)
      : thrust_n(Eigen::VectorXd::Zero(rotor_count)),
        tilt_rad(Eigen::VectorXd::Zero(rotor_count)) {}
};

struct ActuatorState {
  Eigen::VectorXd thrust_n;            // motor thrust after the lag, before tilt loss
  Eigen::VectorXd effective_thrust_n;  // along the tilted rotor axis, after tilt loss
  Eigen::VectorXd speed_rad_s;         // from thrust_n
  Eigen::VectorXd tilt_rad;
  Eigen::VectorXd tilt_rate_rad_s;  // over the last step
};

struct ActuatorModelOptions {
  // Use the vehicle file's tilt_thrust_loss_per_rad; false models none.
  bool tilt_thrust_loss = true;
};

class ActuatorModel {
 public:
  explicit ActuatorModel(const VehicleSpec& vehicle, const ActuatorModelOptions& options = {});

  int rotor_count() const { return static_cast<int>(rotors_.size()); }
  double tilt_thrust_loss_per_rad() const { return tilt_thrust_loss_per_rad_; }
  const ActuatorState& state() const { return state_; }

  // Motors stopped, tilts neutral, nothing moving.
  void reset();
  // At rest at these values, clamped to [0, thrust_max_n] and the tilt range (e.g. hovering).
  void reset(const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
             const Eigen::Ref<const Eigen::VectorXd>& tilt_rad);

  // Advance by dt_s > 0. The command's arrays hold rotor_count() entries; throws
  // std::invalid_argument otherwise.
  void step(const ActuatorCommand& command, double dt_s);

 private:
  void update_derived(int rotor);

  std::vector<RotorSpec> rotors_;
  double tilt_thrust_loss_per_rad_;
  ActuatorState state_;
};

}  // namespace omni::model
