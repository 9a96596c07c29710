#pragma once

// The true vehicle state the sensor models corrupt, as the physics hands it over: plain Eigen
// values, no DDS. Conventions (DESIGN §2): world NED, body FRD, SI units; the attitude is a unit
// Hamilton quaternion rotating body vectors into the world.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::hal_sim {

struct TruthSample {
  double t_s = 0.0;  // sim time at which this state holds: >= 0, non-decreasing between calls
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();
  // Kinematic acceleration of the body origin (gravity included: 0 at rest, g in free fall).
  Eigen::Vector3d acceleration_ned_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD -> world NED
  Eigen::Vector3d angular_velocity_frd_rad_s = Eigen::Vector3d::Zero();
};

}  // namespace omni::hal_sim
