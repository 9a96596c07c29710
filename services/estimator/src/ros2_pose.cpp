#include "omni/estimator/ros2_pose.hpp"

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

}  // namespace omni::estimator
