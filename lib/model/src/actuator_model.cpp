#include "omni/model/actuator_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omni/model/rotor_force_split.hpp"

namespace omni::model {
namespace {

double motor_target_n(const RotorSpec& rotor, double command_n, bool armed) {
  if (!armed || !std::isfinite(command_n)) return 0.0;
  return std::clamp(command_n, rotor.thrust_min_n, rotor.thrust_max_n);
}

double lagged(double value, double target, double tau_s, double dt_s) {
  return value + (target - value) * -std::expm1(-dt_s / tau_s);
}

}  // namespace

ActuatorModel::ActuatorModel(const VehicleSpec& vehicle, const ActuatorModelOptions& options)
    : rotors_(vehicle.rotors),
      tilt_thrust_loss_per_rad_(options.tilt_thrust_loss ? vehicle.tilt_thrust_loss_per_rad : 0.0) {
  const Eigen::Index n = rotor_count();
  state_.thrust_n = Eigen::VectorXd::Zero(n);
  state_.effective_thrust_n = Eigen::VectorXd::Zero(n);
  state_.speed_rad_s = Eigen::VectorXd::Zero(n);
  state_.tilt_rad = Eigen::VectorXd::Zero(n);
  state_.tilt_rate_rad_s = Eigen::VectorXd::Zero(n);
}

void ActuatorModel::reset() {
  state_.thrust_n.setZero();
  state_.tilt_rad.setZero();
  state_.tilt_rate_rad_s.setZero();
  for (int i = 0; i < rotor_count(); ++i) update_derived(i);
}

void ActuatorModel::reset(const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                          const Eigen::Ref<const Eigen::VectorXd>& tilt_rad) {
  if (thrust_n.size() != rotor_count() || tilt_rad.size() != rotor_count()) {
    throw std::invalid_argument("ActuatorModel::reset: thrust and tilt need one entry a rotor");
  }
  for (int i = 0; i < rotor_count(); ++i) {
    const RotorSpec& rotor = rotors_[static_cast<std::size_t>(i)];
    state_.thrust_n[i] = std::clamp(thrust_n[i], 0.0, rotor.thrust_max_n);
    state_.tilt_rad[i] = std::clamp(tilt_rad[i], rotor.tilt_min_rad, rotor.tilt_max_rad);
    state_.tilt_rate_rad_s[i] = 0.0;
    update_derived(i);
  }
}

void ActuatorModel::step(const ActuatorCommand& command, double dt_s) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("ActuatorModel::step: dt must be > 0");
  if (command.thrust_n.size() != rotor_count() || command.tilt_rad.size() != rotor_count()) {
    throw std::invalid_argument("ActuatorModel::step: the command needs one entry a rotor");
  }
  for (int i = 0; i < rotor_count(); ++i) {
    const RotorSpec& rotor = rotors_[static_cast<std::size_t>(i)];

    double& thrust = state_.thrust_n[i];
    const double thrust_target = motor_target_n(rotor, command.thrust_n[i], command.armed);
    const double motor_tau = thrust_target > thrust ? rotor.motor_tau_up_s : rotor.motor_tau_down_s;
    thrust = lagged(thrust, thrust_target, motor_tau, dt_s);

    double& tilt = state_.tilt_rad[i];
    const double tilt_command = std::isfinite(command.tilt_rad[i]) ? command.tilt_rad[i] : tilt;
    const double tilt_target = std::clamp(tilt_command, rotor.tilt_min_rad, rotor.tilt_max_rad);
    const double max_change = rotor.servo_rate_max_rad_s * dt_s;
    const double previous_tilt = tilt;
    if (rotor.servo_tau_s > 0.0) {
      const double change = lagged(0.0, tilt_target - tilt, rotor.servo_tau_s, dt_s);
      tilt += std::clamp(change, -max_change, max_change);
    } else if (std::abs(tilt_target - tilt) <= max_change) {
      tilt = tilt_target;  // land on it exactly: tilt + (target - tilt) can miss by an ulp
    } else {
      tilt += std::copysign(max_change, tilt_target - tilt);
    }
    tilt = std::clamp(tilt, rotor.tilt_min_rad, rotor.tilt_max_rad);
    state_.tilt_rate_rad_s[i] = (tilt - previous_tilt) / dt_s;

    update_derived(i);
  }
}

void ActuatorModel::update_derived(int i) {
  const RotorSpec& rotor = rotors_[static_cast<std::size_t>(i)];
  const double loss_factor =
      std::max(0.0, 1.0 - tilt_thrust_loss_per_rad_ * std::abs(state_.tilt_rad[i]));
  state_.effective_thrust_n[i] = state_.thrust_n[i] * loss_factor;
  state_.speed_rad_s[i] = rotor_speed_rad_s(rotor, state_.thrust_n[i]);
}

}  // namespace omni::model
