#include "omni/controller/jerk_limited_segment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omni::controller {

double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

JerkLimitedSegment::JerkLimitedSegment(const Eigen::Vector3d& from, double yaw_from,
                                       const Eigen::Vector3d& to, double yaw_to,
                                       const SegmentLimits& limits)
    : from_(from), delta_(to - from), yaw_from_(yaw_from), yaw_delta_(wrap_pi(yaw_to - yaw_from)) {
  const double l = delta_.norm();
  const double y = std::abs(yaw_delta_);
  if (l <= 0.0 && y <= 0.0) return;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Limits on sigma: the tighter of the translation's and the yaw's.
  const double v = std::min(l > 0 ? limits.speed_max_m_s / l : kInf,
                            y > 0 ? limits.yaw_rate_max_rad_s / y : kInf);
  const double a = std::min(l > 0 ? limits.accel_max_m_s2 / l : kInf,
                            y > 0 ? limits.yaw_accel_max_rad_s2 / y : kInf);
  const double j = std::min(l > 0 ? limits.jerk_max_m_s3 / l : kInf,
                            y > 0 ? limits.yaw_jerk_max_rad_s3 / y : kInf);
  jerk_ = j;
  // Case 1: the speed limit is reached.
  if (v * j >= a * a) {
    tj_ = a / j;
    ta_ = tj_ + v / a;
  } else {
    tj_ = std::sqrt(v / j);
    ta_ = 2.0 * tj_;
  }
  tv_ = 1.0 / v - ta_;
  if (tv_ < 0.0) {
    // Case 2: too short to reach it.
    tv_ = 0.0;
    if (1.0 >= 2.0 * a * a * a / (j * j)) {
      tj_ = a / j;
      ta_ = tj_ / 2.0 + std::sqrt(tj_ * tj_ / 4.0 + 1.0 / a);
    } else {
      tj_ = std::cbrt(1.0 / (2.0 * j));
      ta_ = 2.0 * tj_;
    }
  }
  a_lim_ = j * tj_;
  v_lim_ = (ta_ - tj_) * a_lim_;
}

void JerkLimitedSegment::accel_phase(double t, double& s, double& v, double& a) const {
  if (t < tj_) {
    s = jerk_ * t * t * t / 6.0;
    v = jerk_ * t * t / 2.0;
    a = jerk_ * t;
  } else if (t < ta_ - tj_) {
    s = a_lim_ / 6.0 * (3.0 * t * t - 3.0 * tj_ * t + tj_ * tj_);
    v = a_lim_ * (t - tj_ / 2.0);
    a = a_lim_;
  } else {
    const double r = ta_ - t;
    s = v_lim_ * ta_ / 2.0 - v_lim_ * r + jerk_ * r * r * r / 6.0;
    v = v_lim_ - jerk_ * r * r / 2.0;
    a = jerk_ * r;
  }
}

void JerkLimitedSegment::sample(double t, Reference& out) const {
  const double total = duration_s();
  double s = 1.0, v = 0.0, a = 0.0;
  if (total > 0.0 && t < total) {
    t = std::max(t, 0.0);
    if (t <= ta_) {
      accel_phase(t, s, v, a);
    } else if (t <= ta_ + tv_) {
      s = v_lim_ * ta_ / 2.0 + v_lim_ * (t - ta_);
      v = v_lim_;
      a = 0.0;
    } else {
      accel_phase(total - t, s, v, a);
      s = 1.0 - s;
      a = -a;
    }
  }
  out.position_ned_m = from_ + s * delta_;
  out.velocity_ned_m_s = v * delta_;
  out.acceleration_ned_m_s2 = a * delta_;
  out.yaw_rad = wrap_pi(yaw_from_ + s * yaw_delta_);
  out.yaw_rate_rad_s = v * yaw_delta_;
}

}  // namespace omni::controller
