#include "omni/model/ground_contact.hpp"

#include <algorithm>
#include <cmath>

namespace omni::model {
namespace {

// The yaw-only attitude with the same heading as q (heading of the body x axis).
Eigen::Quaterniond level_attitude(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d forward_ned = q * Eigen::Vector3d::UnitX();
  const double yaw_rad = std::atan2(forward_ned.y(), forward_ned.x());
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

}  // namespace

GroundContact::GroundContact(const GroundContactOptions& options) : options_(options) {}

void GroundContact::reset(RigidBodyState& state) {
  status_ = GroundContactStatus{};
  if (!options_.enabled) return;
  if (state.position_ned_m.z() >= 0.0) {
    state.position_ned_m.z() = 0.0;
    status_.on_ground = true;
  }
}

bool GroundContact::holds(const Eigen::Vector3d& free_com_acceleration_ned_m_s2) const {
  return options_.enabled && status_.on_ground && free_com_acceleration_ned_m_s2.z() >= 0.0;
}

void GroundContact::hold(RigidBodyState& state, double dt_s) {
  status_.touched_down_last_step = false;
  status_.on_ground = true;
  state.position_ned_m.z() = 0.0;
  state.velocity_ned_m_s.setZero();
  state.angular_velocity_frd_rad_s.setZero();
  const Eigen::Quaterniond level = level_attitude(state.attitude);
  const double tau = options_.leveling_time_constant_s;
  const double blend = tau > 0.0 ? 1.0 - std::exp(-dt_s / tau) : 1.0;
  state.attitude = state.attitude.slerp(blend, level).normalized();
}

void GroundContact::after_free_step(RigidBodyState& state) {
  status_.touched_down_last_step = false;
  if (!options_.enabled) return;
  if (state.position_ned_m.z() > 0.0) {
    if (!status_.on_ground) {
      status_.touched_down_last_step = true;
      ++status_.touchdown_count;
      status_.last_touchdown_speed_m_s = std::max(state.velocity_ned_m_s.z(), 0.0);
    }
    state.position_ned_m.z() = 0.0;
    if (state.velocity_ned_m_s.z() > 0.0) state.velocity_ned_m_s.z() = 0.0;
    status_.on_ground = true;
  } else if (state.position_ned_m.z() < 0.0) {
    status_.on_ground = false;
  }
}

}  // namespace omni::model
