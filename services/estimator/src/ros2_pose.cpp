#include "omni/estimator/ros2_pose.hpp"

#include <time.h>

namespace omni::estimator {

Ros2Pose enu_flu_to_ned_frd(const Eigen::Vector3d& p_enu, const Eigen::Quaterniond& q_enu_flu) {
  Eigen::Matrix3d ned_from_enu;
  ned_from_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d flu_from_frd = Eigen::Vector3d(1, -1, -1).asDiagonal();
  Ros2Pose out;
  out.position_ned_m = ned_from_enu * p_enu;
  const Eigen::Matrix3d r = ned_from_enu * q_enu_flu.normalized().toRotationMatrix() * flu_from_frd;
  out.attitude = Eigen::Quaterniond(r).normalized();
  if (out.attitude.w() < 0.0) out.attitude.coeffs() = -out.attitude.coeffs();
  // Only the frame changes, not the norm: the pipeline's check then judges the quaternion the
  // driver sent, and a zero or scaled one (some drivers' "not tracked") is refused, not made unit.
  out.attitude.coeffs() *= q_enu_flu.norm();
  return out;
}

std::uint64_t ros_stamp_to_monotonic_ns(std::int32_t sec, std::uint32_t nanosec,
                                        std::uint64_t realtime_now_ns,
                                        std::uint64_t monotonic_now_ns, std::uint64_t max_age_ns,
                                        bool* used_arrival) {
  const bool valid_stamp = sec >= 0 && nanosec < 1'000'000'000u;
  const std::uint64_t stamp_rt =
      valid_stamp ? static_cast<std::uint64_t>(sec) * 1'000'000'000ull + nanosec : 0;
  const bool usable = valid_stamp && stamp_rt <= realtime_now_ns &&
                      realtime_now_ns - stamp_rt <= max_age_ns &&
                      realtime_now_ns - stamp_rt <= monotonic_now_ns;
  if (used_arrival != nullptr) *used_arrival = !usable;
  if (!usable) return monotonic_now_ns;
  return monotonic_now_ns - (realtime_now_ns - stamp_rt);
}

ArrivalClocks ArrivalClocks::now() {
  timespec rt{};
  timespec mono{};
  clock_gettime(CLOCK_REALTIME, &rt);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  const auto ns = [](const timespec& t) {
    return static_cast<std::uint64_t>(t.tv_sec) * 1'000'000'000ull +
           static_cast<std::uint64_t>(t.tv_nsec);
  };
  return {ns(rt), ns(mono)};
}

msg::MocapPose Ros2PoseIntake::pose(const Eigen::Vector3d& position_enu_m,
                                    const Eigen::Quaterniond& attitude_enu_flu,
                                    std::int32_t stamp_sec, std::uint32_t stamp_nanosec,
                                    ArrivalClocks arrival, std::uint32_t clock_id,
                                    bool* used_arrival) {
  const Ros2Pose ned = enu_flu_to_ned_frd(position_enu_m, attitude_enu_flu);
  const std::uint64_t stamp =
      ros_stamp_to_monotonic_ns(stamp_sec, stamp_nanosec, arrival.realtime_ns, arrival.monotonic_ns,
                                max_age_ns_, used_arrival);
  msg::MocapPose out{};
  out.hdr = {stamp, stamp, ++seq_, clock_id};
  out.position_ned_m = {ned.position_ned_m.x(), ned.position_ned_m.y(), ned.position_ned_m.z()};
  out.attitude_wxyz = {ned.attitude.w(), ned.attitude.x(), ned.attitude.y(), ned.attitude.z()};
  // ROS's PoseStamped has no tracking flag: a NaN or zero orientation (some drivers' "not
  // tracked") is left to fail the pipeline's checks.
  out.tracking_valid = true;
  out.source = msg::MOCAP_SOURCE_ROS2;
  return out;
}

}  // namespace omni::estimator
