#ifndef OMNI_CONTROLLER_CONTROL_TYPES_HPP
#define OMNI_CONTROLLER_CONTROL_TYPES_HPP

// The values passed between the stages of the cascade. World frame NED, body
// frame FRD, quaternions Hamilton body -> world (DESIGN.md §2), SI units.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::controller {

struct Estimate {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_frd_rad_s = Eigen::Vector3d::Zero();
};

// What the vehicle should do now: the trajectory's sample at this state.
struct Reference {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_m_s = Eigen::Vector3d::Zero();       // feed-forward
  Eigen::Vector3d acceleration_ned_m_s2 = Eigen::Vector3d::Zero();  // feed-forward
  double yaw_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // for kFixed
  std::uint8_t attitude_mode = 0;                                // msg::ATTITUDE_*
  // Without a valid position the position loop is open: the velocity (or,
  // without that, zero velocity) is tracked directly.
  bool position_valid = true;
  bool velocity_valid = true;
  bool acceleration_valid = true;
};

// The allocator's report on the previous wrench: what it could not give.
struct AllocatorFeedback {
  bool saturated = false;
  Eigen::Vector3d unallocated_force_frd_n = Eigen::Vector3d::Zero();    // requested - achieved
  Eigen::Vector3d unallocated_torque_frd_nm = Eigen::Vector3d::Zero();  // requested - achieved
};

struct BodyWrench {
  Eigen::Vector3d force_frd_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_frd_nm = Eigen::Vector3d::Zero();
};

}  // namespace omni::controller

#endif
