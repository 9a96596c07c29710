#ifndef OMNI_MODEL_THRUST_ATTITUDE_HPP
#define OMNI_MODEL_THRUST_ATTITUDE_HPP

// The attitude a multicopter takes to point its thrust, and the yaw of an attitude. Shared by
// the controller's conventional mode and the simulated HAL's fallback lander, which must fly
// the same law PX4 does.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::model {

// PX4's bodyzToAttitude: body z along -thrust_ned (a zero thrust counts as level), body x as
// close to the yaw direction as body z allows; a thrust pointing down keeps the nose.
Eigen::Quaterniond attitude_from_thrust(const Eigen::Vector3d& thrust_ned, double yaw_rad);

// Yaw of a body-to-NED attitude (ZYX Euler), rad in (-pi, pi].
double yaw_of(const Eigen::Quaterniond& q);

}  // namespace omni::model

#endif
