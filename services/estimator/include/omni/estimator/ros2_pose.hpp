#ifndef OMNI_ESTIMATOR_ROS2_POSE_HPP
#define OMNI_ESTIMATOR_ROS2_POSE_HPP

// From a ROS 2 mocap driver's geometry_msgs/PoseStamped (REP 103: world ENU, body FLU, stamp
// on the driver's ROS clock, i.e. CLOCK_REALTIME) to the estimator's pose (DESIGN.md §2: world
// NED, body FRD, stamps on CLOCK_MONOTONIC). Done only here.
//
//   p_ned = (y, x, −z) of the ENU position (x, y, z)
//   R_ned_frd = R_ned_enu · R_enu_flu · R_flu_frd,  R_ned_enu = [[0,1,0],[1,0,0],[0,0,−1]],
//   R_flu_frd = diag(1, −1, −1)
//
// The stamp moves between clocks by the offset CLOCK_REALTIME − CLOCK_MONOTONIC read at
// arrival. Limits: a driver on another machine needs its clock synchronised (chrony/PTP) to
// this one's; a stamp that is in the future or more than max_age old is replaced by the
// arrival time (drivers that stamp with 0 exist), which forgoes latency compensation.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::estimator {

struct Ros2Pose {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // FRD -> NED, w >= 0
};

Ros2Pose enu_flu_to_ned_frd(const Eigen::Vector3d& position_enu_m,
                            const Eigen::Quaterniond& attitude_enu_flu);

// The driver's stamp on CLOCK_MONOTONIC; `used_arrival` tells when it had to fall back.
std::uint64_t ros_stamp_to_monotonic_ns(std::int32_t sec, std::uint32_t nanosec,
                                        std::uint64_t realtime_now_ns,
                                        std::uint64_t monotonic_now_ns, std::uint64_t max_age_ns,
                                        bool* used_arrival = nullptr);

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_ROS2_POSE_HPP
