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
  return msg::mocap_pose_fault(pose, limits.pose);
}

}  // namespace omni::estimator
