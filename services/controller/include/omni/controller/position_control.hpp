#ifndef OMNI_CONTROLLER_POSITION_CONTROL_HPP
#define OMNI_CONTROLLER_POSITION_CONTROL_HPP

// PX4's multicopter position cascade (PositionControl): position P to a
// velocity setpoint with the trajectory's velocity fed forward, then a
// velocity PID to an acceleration setpoint with the trajectory's
// acceleration fed forward. D acts on the rate of the velocity error, taken
// as the trajectory's acceleration minus the measured velocity's filtered
// derivative: the reference part is the smooth feedforward, never a
// differentiated setpoint, so setpoint steps do not kick. (PX4 damps the
// measured derivative alone, which takes kd of the feedforward back on every
// ramp; on the square that was 5 cm of lag and overshoot at each corner.)
//
// Anti-windup by back-calculation: each axis integrates the velocity error
// plus (achievable - requested acceleration) / P, where "achievable" is the
// setpoint after the limits below, minus what the allocator reported it
// could not give on the last step. A saturated axis therefore stops winding
// up; an unsaturated one integrates the plain error.
//
// Limits: |v_xy| <= vel_xy_max, v_z in [-up, down]; a_z in [-up, down];
// |a_xy| <= the caller's horizontal limit (tilt-based in conventional mode,
// the allocator's level envelope in omni mode); the vertical axis has
// priority, as in PX4.

#include <Eigen/Core>

#include "omni/controller/control_types.hpp"
#include "omni/controller/controller_config.hpp"

namespace omni::controller {

class PositionControl {
 public:
  void reset();

  // The acceleration setpoint, NED m/s^2 (gravity not included: a hover is 0).
  // `accel_xy_max` is the horizontal limit for this step; `unallocated_accel`
  // is the allocator's shortfall on the previous step in NED m/s^2.
  Eigen::Vector3d update(const ControllerConfig& c, const Reference& ref, const Estimate& est,
                         double dt_s, double accel_xy_max,
                         const Eigen::Vector3d& unallocated_accel_ned);

  const Eigen::Vector3d& velocity_setpoint() const { return vel_sp_; }
  const Eigen::Vector3d& integrator() const { return integral_; }

 private:
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_dot_ = Eigen::Vector3d::Zero();
  bool have_last_ = false;
};

}  // namespace omni::controller

#endif
