#include "omni/controller/input_checks.hpp"

#include <cmath>

namespace omni::controller {

namespace {

bool finite_within(const double* v, int n, double limit) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i]) || std::abs(v[i]) > limit) return false;
  return true;
}

bool unit_quaternion(const double* q) {
  if (!finite_within(q, 4, 1.1)) return false;
  const double n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  return std::abs(n - 1.0) < 1e-3;
}

}  // namespace

const char* check_state(const msg::VehicleState& s) {
  if (s.status > msg::ESTIMATE_LOST) return "unknown estimate status";
  if (!finite_within(s.position_ned_m.data(), 3, kMaxPosition_m))
    return "position not finite or absurd";
  if (!finite_within(s.velocity_ned_m_s.data(), 3, kMaxSpeed_m_s))
    return "velocity not finite or absurd";
  if (!unit_quaternion(s.attitude_wxyz.data())) return "attitude not a unit quaternion";
  if (!finite_within(s.angular_velocity_frd_rad_s.data(), 3, kMaxRate_rad_s))
    return "angular velocity not finite or absurd";
  return nullptr;
}

const char* check_setpoint(const msg::TrajectorySetpoint& s) {
  if (!finite_within(s.position_ned_m.data(), 3, kMaxPosition_m))
    return "position not finite or absurd";
  if (!finite_within(s.velocity_ned_m_s.data(), 3, kMaxSpeed_m_s))
    return "velocity not finite or absurd";
  if (!finite_within(s.acceleration_ned_m_s2.data(), 3, kMaxAccel_m_s2))
    return "acceleration not finite or absurd";
  if (!std::isfinite(s.yaw_rad) || std::abs(s.yaw_rad) > 10.0) return "yaw not finite or absurd";
  if (!std::isfinite(s.yaw_rate_rad_s) || std::abs(s.yaw_rate_rad_s) > kMaxRate_rad_s)
    return "yaw rate not finite or absurd";
  if (s.attitude_mode > msg::ATTITUDE_MIN_TILT) return "unknown attitude mode";
  if (s.attitude_mode == msg::ATTITUDE_FIXED && !unit_quaternion(s.attitude_wxyz.data()))
    return "fixed attitude not a unit quaternion";
  if (!s.position_valid && !s.velocity_valid) return "neither position nor velocity valid";
  return nullptr;
}

const char* check_allocator_status(const msg::AllocatorStatus& s) {
  if (!finite_within(s.unallocated_force_frd_n.data(), 3, kMaxWrench) ||
      !finite_within(s.unallocated_torque_frd_nm.data(), 3, kMaxWrench))
    return "unallocated wrench not finite or absurd";
  return nullptr;
}

const char* check_hal_status(const msg::HalStatus& s) {
  if (!std::isfinite(s.battery_remaining) || s.battery_remaining > 1.0 ||
      (s.battery_remaining < 0.0 && s.battery_remaining != -1.0))
    return "battery_remaining outside 0..1 (or -1 unknown)";
  return nullptr;
}

}  // namespace omni::controller
