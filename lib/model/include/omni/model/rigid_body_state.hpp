#pragma once

// The 6-DOF state of the vehicle, and the external inputs besides the rotors.
// The position and velocity are those of the body origin (the point rotor positions and the
// CoM offset are measured from, and the point a motion-capture rigid body is usually defined
// at), not of the centre of mass.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::model {

struct RigidBodyState {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // Hamilton, body -> world
  Eigen::Vector3d angular_velocity_frd_rad_s = Eigen::Vector3d::Zero();
};

// Disturbances of the paper's model: f_D in the world frame, tau_D in the body frame.
struct Disturbance {
  Eigen::Vector3d force_ned_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_frd_nm = Eigen::Vector3d::Zero();
};

}  // namespace omni::model
