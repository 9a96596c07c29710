#ifndef OMNI_ESTIMATOR_INPUT_CHECKS_HPP
#define OMNI_ESTIMATOR_INPUT_CHECKS_HPP

// What an imu or mocap_pose must satisfy before it reaches the filter. Each check returns a
// static reason string for the rate-limited log, or nullptr when the value is usable.

#include "omni/msg/imu.hpp"
#include "omni/msg/mocap_pose.hpp"
#include "omni/msg/mocap_pose_check.hpp"

namespace omni::estimator {

struct InputLimits {
  double max_gyro_rad_s = 35.0;   // 2000 °/s, the usual MEMS full scale
  double max_accel_m_s2 = 160.0;  // 16 g
  msg::MocapPoseLimits pose;      // the rule omni-hal-px4 holds the poses it forwards to, too
};

const char* check_imu(const msg::Imu& imu, const InputLimits& limits);
const char* check_mocap(const msg::MocapPose& pose, const InputLimits& limits);

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_INPUT_CHECKS_HPP
