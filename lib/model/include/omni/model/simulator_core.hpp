#pragma once

// One vehicle's physics, one fixed step at a time: actuator commands in, state out. The HAL
// simulator wraps it with sensors, clocks and the bus; controller tests run it in-process.
//
// Method, per step of options.dt_s with the command and disturbance held (zero-order hold):
//   1. ActuatorModel::step: motor lag and saturation, servo rate/lag/range, tilt thrust loss.
//   2. RotorWrenchMap::wrench of the actuators' state at the END of step 1 (so a command acts
//      within the step it is given; the lag already models the delay), about the body origin.
//   3. GroundContact: if the ground carries the vehicle, hold it; otherwise one RK4 step of
//      RigidBodyDynamics with that wrench held, then resolve touchdown / lift-off.
//   4. The acceleration of the body origin at the end of the step is kept for IMU models.
// Time is step_count * dt_s, so it does not accumulate rounding.
//
// Limits: those of the four parts (see their headers). Switches for the paper's flight effects:
// com_offset (the file's com_offset_frd_m, else zero), tilt_thrust_loss (the file's
// tilt_thrust_loss_per_rad, else zero), lateral_drag.
// All storage is allocated in the constructor; step() allocates nothing.

#include <cstdint>

#include <Eigen/Core>

#include "omni/model/actuator_model.hpp"
#include "omni/model/ground_contact.hpp"
#include "omni/model/lateral_drag_torque.hpp"
#include "omni/model/rigid_body_dynamics.hpp"
#include "omni/model/rigid_body_state.hpp"
#include "omni/model/rotor_wrench_map.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/model/wrench.hpp"

namespace omni::model {

struct SimulatorOptions {
  double dt_s = 1e-3;
  LateralDragTorque lateral_drag = LateralDragTorque::kInclude;
  bool com_offset = true;
  bool tilt_thrust_loss = true;
  GroundContactOptions ground;
};

class SimulatorCore {
 public:
  // Throws std::invalid_argument for dt_s <= 0 or a vehicle without rotors. Starts at the
  // origin, level, at rest on the ground, motors stopped.
  explicit SimulatorCore(const VehicleSpec& vehicle, const SimulatorOptions& options = {});

  // Motors stopped, tilts neutral, time 0. A state at or below z = 0 starts on the ground.
  void reset(const RigidBodyState& initial);
  // The same with the actuators at rest at these values, e.g. the hover thrust in the air.
  void reset(const RigidBodyState& initial, const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
             const Eigen::Ref<const Eigen::VectorXd>& tilt_rad);

  void step(const ActuatorCommand& command, const Disturbance& disturbance = {});

  // Props off (a bring-up actuator test): motors and servos move as commanded, but the rotors
  // push nothing, so the rotor wrench is zero.
  void set_props_fitted(bool fitted) { props_fitted_ = fitted; }
  bool props_fitted() const { return props_fitted_; }

  // A disarmed command sized for this vehicle, to fill in and reuse every step.
  ActuatorCommand make_command() const { return ActuatorCommand(rotor_count()); }

  int rotor_count() const { return actuators_.rotor_count(); }
  double dt_s() const { return options_.dt_s; }
  std::int64_t step_count() const { return step_count_; }
  double time_s() const { return static_cast<double>(step_count_) * options_.dt_s; }

  const VehicleSpec& vehicle() const { return vehicle_; }
  const SimulatorOptions& options() const { return options_; }
  const RigidBodyDynamics& dynamics() const { return dynamics_; }
  const RotorWrenchMap& wrench_map() const { return wrench_map_; }

  const RigidBodyState& state() const { return state_; }
  const ActuatorState& actuators() const { return actuators_.state(); }
  const GroundContactStatus& ground() const { return ground_.status(); }
  // The rotor wrench about the body origin applied over the last step.
  const Wrench& rotor_wrench_frd() const { return rotor_wrench_frd_; }
  // The body origin's acceleration at the end of the last step; zero while resting.
  const Eigen::Vector3d& acceleration_ned_m_s2() const { return acceleration_ned_m_s2_; }

 private:
  VehicleSpec vehicle_;
  SimulatorOptions options_;
  RigidBodyDynamics dynamics_;
  RotorWrenchMap wrench_map_;
  ActuatorModel actuators_;
  GroundContact ground_;

  RigidBodyState state_;
  Wrench rotor_wrench_frd_;
  Eigen::Vector3d acceleration_ned_m_s2_ = Eigen::Vector3d::Zero();
  std::int64_t step_count_ = 0;
  bool props_fitted_ = true;
};

}  // namespace omni::model
