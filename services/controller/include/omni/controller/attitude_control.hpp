#ifndef OMNI_CONTROLLER_ATTITUDE_CONTROL_HPP
#define OMNI_CONTROLLER_ATTITUDE_CONTROL_HPP

// PX4's quaternion attitude P (AttitudeControl, Brescianini et al.): the
// reduced attitude (body z onto its setpoint) is corrected with full
// authority, the remaining yaw only with the weight yaw_p / roll_p, so a
// large yaw error cannot crowd out roll and pitch. The output is a body rate
// setpoint, rad/s, limited per axis, with the yaw-rate feed-forward added
// about the world z axis.
//
// model::attitude_from_thrust is PX4's bodyzToAttitude. Conventional mode
// uses it; omni mode does not (the paper's override), except for the min-tilt
// strategy's excess.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/controller/controller_config.hpp"
#include "omni/model/thrust_attitude.hpp"

namespace omni::controller {

using model::attitude_from_thrust;
using model::yaw_of;
Eigen::Quaterniond level_attitude(double yaw_rad);
// Tilt of body z from the world's down axis, rad.
double tilt_of(const Eigen::Quaterniond& q);

Eigen::Vector3d attitude_rate_setpoint(const ControllerConfig& c, const Eigen::Quaterniond& q,
                                       const Eigen::Quaterniond& q_sp, double yaw_rate_ff);

}  // namespace omni::controller

#endif
