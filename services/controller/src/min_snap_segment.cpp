#include "omni/controller/min_snap_segment.hpp"

#include <algorithm>
#include <cmath>

namespace omni::controller {

double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

MinSnapSegment::MinSnapSegment(const Eigen::Vector3d& from, double yaw_from,
                               const Eigen::Vector3d& to, double yaw_to,
                               const SegmentLimits& limits)
    : from_(from), delta_(to - from), yaw_from_(yaw_from), yaw_delta_(wrap_pi(yaw_to - yaw_from)) {
  const double l = delta_.norm();
  const double y = std::abs(yaw_delta_);
  duration_ = std::max({kPeakSpeed * l / limits.speed_max_m_s,
                        std::sqrt(kPeakAccel * l / limits.accel_max_m_s2),
                        kPeakSpeed * y / limits.yaw_rate_max_rad_s});
}

void MinSnapSegment::sample(double t, Reference& out) const {
  double s = 1.0, ds = 0.0, dds = 0.0;
  if (duration_ > 0.0) {
    const double tau = std::clamp(t / duration_, 0.0, 1.0);
    const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau;
    const double u = 1.0 - tau;
    s = t4 * (35.0 - 84.0 * tau + 70.0 * t2 - 20.0 * t3);
    ds = 140.0 * t3 * u * u * u / duration_;
    dds = 420.0 * t2 * u * u * (1.0 - 2.0 * tau) / (duration_ * duration_);
  }
  out.position_ned_m = from_ + s * delta_;
  out.velocity_ned_m_s = ds * delta_;
  out.acceleration_ned_m_s2 = dds * delta_;
  out.yaw_rad = wrap_pi(yaw_from_ + s * yaw_delta_);
  out.yaw_rate_rad_s = ds * yaw_delta_;
}

}  // namespace omni::controller
