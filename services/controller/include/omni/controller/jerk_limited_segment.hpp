#ifndef OMNI_CONTROLLER_JERK_LIMITED_SEGMENT_HPP
#define OMNI_CONTROLLER_JERK_LIMITED_SEGMENT_HPP

// A rest-to-rest segment on a straight line with a jerk-limited ("double S")
// time law (Biagiotti & Melchiorri, Trajectory Planning for Automatic
// Machines, §3.4): jerk +-J, then constant acceleration, then cruise, and the
// mirror image, so velocity and acceleration are continuous and zero at both
// ends: the vehicle stops at each waypoint. Yaw moves in proportion to the
// distance covered, along the shorter way round.
//
// The law is planned on the path fraction sigma in [0, 1], with each limit
// divided by what one unit of sigma costs (the distance, the yaw change), so
// the tighter of the translation and yaw limits decides. Limits reached:
// speed, acceleration and jerk where the segment is long enough; a short
// segment reaches fewer. Sampling allocates nothing.

#include <Eigen/Core>

#include "omni/controller/control_types.hpp"

namespace omni::controller {

struct SegmentLimits {
  double speed_max_m_s = 1.0;
  double accel_max_m_s2 = 1.0;
  double yaw_rate_max_rad_s = 0.785;
  double jerk_max_m_s3 = 10.0;
  // Yaw's own acceleration and jerk limits, for segments that only turn.
  double yaw_accel_max_rad_s2 = 2.0;
  double yaw_jerk_max_rad_s3 = 10.0;
};

class JerkLimitedSegment {
 public:
  JerkLimitedSegment() = default;
  JerkLimitedSegment(const Eigen::Vector3d& from, double yaw_from, const Eigen::Vector3d& to,
                     double yaw_to, const SegmentLimits& limits);

  double duration_s() const { return 2.0 * ta_ + tv_; }
  // The reference at t seconds into the segment (clamped to [0, duration]).
  // Fills position, velocity, acceleration, yaw and yaw rate.
  void sample(double t, Reference& out) const;

 private:
  // sigma and its derivatives in the acceleration phase, t in [0, ta].
  void accel_phase(double t, double& s, double& v, double& a) const;

  Eigen::Vector3d from_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_ = Eigen::Vector3d::Zero();
  double yaw_from_ = 0.0;
  double yaw_delta_ = 0.0;
  double jerk_ = 0.0;  // of sigma
  double tj_ = 0.0;
  double ta_ = 0.0;
  double tv_ = 0.0;
  double a_lim_ = 0.0;
  double v_lim_ = 0.0;
};

// The angle wrapped into (-pi, pi].
double wrap_pi(double a);

}  // namespace omni::controller

#endif
