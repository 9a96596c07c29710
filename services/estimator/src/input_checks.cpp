#include "omni/estimator/input_checks.hpp"

#include <array>
#include <cmath>

namespace omni::estimator {
namespace {

bool finite3(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

double norm3(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace

const char* check_imu(const msg::Imu& imu, const InputLimits& limits) {
  if (!finite3(imu.gyro_frd_rad_s)) return "gyro not finite";
  if (!finite3(imu.accel_frd_m_s2)) return "accel not finite";
  if (norm3(imu.gyro_frd_rad_s) > limits.max_gyro_rad_s) return "gyro beyond full scale";
  if (norm3(imu.accel_frd_m_s2) > limits.max_accel_m_s2) return "accel beyond full scale";
  return nullptr;
}

const char* check_mocap(const msg::MocapPose& pose, const InputLimits& limits) {
  if (!finite3(pose.position_ned_m)) return "position not finite";
  const auto& q = pose.attitude_wxyz;
  if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]) && std::isfinite(q[3]))) {
    return "attitude not finite";
  }
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(qn - 1.0) > limits.quaternion_norm_tolerance) return "attitude not normalised";
  if (norm3(pose.position_ned_m) > limits.max_position_m) return "position out of range";
  if (!std::isfinite(pose.mean_error_m) || pose.mean_error_m < 0.0) return "mean error invalid";
  return nullptr;
}

}  // namespace omni::estimator
