#ifndef OMNI_CONTROLLER_MIN_SNAP_SEGMENT_HPP
#define OMNI_CONTROLLER_MIN_SNAP_SEGMENT_HPP

// A rest-to-rest segment on a straight line, time-parametrised by the
// minimum-snap polynomial s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7:
// velocity, acceleration and jerk are zero at both ends, so the vehicle stops
// at each waypoint. Yaw follows the same profile along the shorter way round.
//
// The duration is the shortest that respects the speed, acceleration and
// yaw-rate limits: the profile's peaks are 35/16 L/T (speed) and
// kPeakAccel L/T^2 (acceleration). Sampling allocates nothing.

#include <Eigen/Core>

#include "omni/controller/control_types.hpp"

namespace omni::controller {

struct SegmentLimits {
  double speed_max_m_s = 1.0;
  double accel_max_m_s2 = 1.0;
  double yaw_rate_max_rad_s = 0.785;
};

class MinSnapSegment {
 public:
  static constexpr double kPeakSpeed = 35.0 / 16.0;  // max s'(tau)
  static constexpr double kPeakAccel = 7.5132;       // max |s''(tau)|, rounded up

  MinSnapSegment() = default;
  MinSnapSegment(const Eigen::Vector3d& from, double yaw_from, const Eigen::Vector3d& to,
                 double yaw_to, const SegmentLimits& limits);

  double duration_s() const { return duration_; }
  // The reference at t seconds into the segment (clamped to [0, duration]).
  // Fills position, velocity, acceleration, yaw and yaw rate.
  void sample(double t, Reference& out) const;

 private:
  Eigen::Vector3d from_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_ = Eigen::Vector3d::Zero();
  double yaw_from_ = 0.0;
  double yaw_delta_ = 0.0;
  double duration_ = 0.0;
};

// The angle wrapped into (-pi, pi].
double wrap_pi(double a);

}  // namespace omni::controller

#endif
