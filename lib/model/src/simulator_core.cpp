#include "omni/model/simulator_core.hpp"

#include <stdexcept>

namespace omni::model {
namespace {

RigidBodyParams body_params(const VehicleSpec& vehicle, const SimulatorOptions& options) {
  RigidBodyParams params = RigidBodyParams::from_vehicle(vehicle);
  if (!options.com_offset) params.com_offset_frd_m.setZero();
  return params;
}

const VehicleSpec& checked(const VehicleSpec& vehicle, const SimulatorOptions& options) {
  if (!(options.dt_s > 0.0)) throw std::invalid_argument("SimulatorCore: dt_s must be > 0");
  if (vehicle.rotors.empty()) throw std::invalid_argument("SimulatorCore: vehicle has no rotors");
  return vehicle;
}

}  // namespace

SimulatorCore::SimulatorCore(const VehicleSpec& vehicle, const SimulatorOptions& options)
    : vehicle_(checked(vehicle, options)),
      options_(options),
      dynamics_(body_params(vehicle, options)),
      wrench_map_(vehicle, options.lateral_drag),
      actuators_(vehicle, ActuatorModelOptions{options.tilt_thrust_loss}),
      ground_(options.ground) {
  reset(RigidBodyState{});
}

void SimulatorCore::reset(const RigidBodyState& initial) {
  actuators_.reset();
  state_ = initial;
  state_.attitude.normalize();
  ground_.reset(state_);
  rotor_wrench_frd_ = Wrench{};
  acceleration_ned_m_s2_.setZero();
  step_count_ = 0;
}

void SimulatorCore::reset(const RigidBodyState& initial,
                          const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                          const Eigen::Ref<const Eigen::VectorXd>& tilt_rad) {
  reset(initial);
  actuators_.reset(thrust_n, tilt_rad);
}

void SimulatorCore::step(const ActuatorCommand& command, const Disturbance& disturbance) {
  const double dt = options_.dt_s;
  actuators_.step(command, dt);
  const ActuatorState& rotors = actuators_.state();
  rotor_wrench_frd_ =
      props_fitted_ ? wrench_map_.wrench(rotors.effective_thrust_n, rotors.tilt_rad) : Wrench{};

  if (ground_.holds(dynamics_.com_acceleration_ned_m_s2(state_, rotor_wrench_frd_, disturbance))) {
    ground_.hold(state_, dt);
    acceleration_ned_m_s2_.setZero();
  } else {
    dynamics_.step(state_, rotor_wrench_frd_, disturbance, dt);
    ground_.after_free_step(state_);
    acceleration_ned_m_s2_ =
        ground_.status().on_ground
            ? Eigen::Vector3d::Zero()
            : dynamics_.accelerations(state_, rotor_wrench_frd_, disturbance).linear_ned_m_s2;
  }
  ++step_count_;
}

}  // namespace omni::model
