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

#include "omni/msg/mocap_pose.hpp"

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

// Both clocks read at one arrival: the offset between them moves the driver's stamp.
struct ArrivalClocks {
  std::uint64_t realtime_ns = 0;
  std::uint64_t monotonic_ns = 0;
  static ArrivalClocks now();
};

// Turns each message of one driver into the mocap_pose the pipeline fuses, numbering them.
class Ros2PoseIntake {
 public:
  explicit Ros2PoseIntake(std::uint64_t max_age_ns) : max_age_ns_(max_age_ns) {}

  // The orientation goes to the pipeline's checks with the norm it came with; `used_arrival`
  // as for ros_stamp_to_monotonic_ns.
  msg::MocapPose pose(const Eigen::Vector3d& position_enu_m,
                      const Eigen::Quaterniond& attitude_enu_flu, std::int32_t stamp_sec,
                      std::uint32_t stamp_nanosec, ArrivalClocks arrival, std::uint32_t clock_id,
                      bool* used_arrival = nullptr);

 private:
  std::uint64_t max_age_ns_;
  std::uint64_t seq_ = 0;
};

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_ROS2_POSE_HPP
