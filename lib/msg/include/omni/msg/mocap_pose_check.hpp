#ifndef OMNI_MSG_MOCAP_POSE_CHECK_HPP
#define OMNI_MSG_MOCAP_POSE_CHECK_HPP

#include <cmath>

#include "omni/msg/mocap_pose.hpp"

namespace omni::msg {

// The bounds every consumer of a mocap pose holds it to: the estimator, and omni-hal-px4 before
// it forwards the pose to PX4's EKF2. One rule, so a pose one of them takes the other does not
// refuse.
struct MocapPoseLimits {
  double max_position_m = 1000.0;
  double quaternion_norm_tolerance = 1e-3;
  // A residual beyond this is no tracking, and forwarded to EKF2 as a variance it would overflow
  // a float.
  static constexpr double kMaxMeanError_m = 1.0;
};

// Why the pose is unusable, as a static string for the rate-limited log, or nullptr.
inline const char* mocap_pose_fault(const MocapPose& pose, const MocapPoseLimits& limits = {}) {
  const auto& p = pose.position_ned_m;
  if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {
    return "position not finite";
  }
  const auto& q = pose.attitude_wxyz;
  if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) && std::isfinite(q[3]))) {
    return "attitude not finite";
  }
  // A zero quaternion is what some drivers send for "not tracked": it is refused here, not
  // normalised into a level attitude.
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::abs(qn - 1.0) <= limits.quaternion_norm_tolerance)) return "attitude not normalised";
  if (!(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) <= limits.max_position_m)) {
    return "position out of range";
  }
  if (!(pose.mean_error_m >= 0.0 && pose.mean_error_m <= MocapPoseLimits::kMaxMeanError_m)) {
    return "mean error invalid";
  }
  return nullptr;
}

}  // namespace omni::msg

#endif  // OMNI_MSG_MOCAP_POSE_CHECK_HPP
