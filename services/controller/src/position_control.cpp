#include "omni/controller/position_control.hpp"

#include <algorithm>
#include <cmath>

namespace omni::controller {

namespace {

constexpr double kVelDotCutoffHz = 5.0;

Eigen::Vector2d limit_norm(const Eigen::Vector2d& v, double max) {
  const double n = v.norm();
  return n > max && n > 0.0 ? Eigen::Vector2d(v * (max / n)) : v;
}

}  // namespace

void PositionControl::reset() {
  integral_.setZero();
  vel_sp_.setZero();
  vel_dot_.setZero();
  have_last_ = false;
}

Eigen::Vector3d PositionControl::update(const ControllerConfig& c, const Reference& ref,
                                        const Estimate& est, double dt_s, double accel_xy_max,
                                        const Eigen::Vector3d& unallocated_accel_ned) {
  Eigen::Vector3d vel_sp = ref.velocity_valid ? ref.velocity_ned_m_s : Eigen::Vector3d::Zero();
  if (ref.position_valid) {
    const Eigen::Vector3d e = ref.position_ned_m - est.position_ned_m;
    vel_sp += Eigen::Vector3d(c.pos_xy_p * e.x(), c.pos_xy_p * e.y(), c.pos_z_p * e.z());
  }
  vel_sp.head<2>() = limit_norm(vel_sp.head<2>(), c.vel_xy_max_m_s);
  vel_sp.z() = std::clamp(vel_sp.z(), -c.vel_z_up_max_m_s, c.vel_z_down_max_m_s);
  vel_sp_ = vel_sp;

  if (have_last_ && dt_s > 0.0) {
    const double alpha = 1.0 - std::exp(-2.0 * M_PI * kVelDotCutoffHz * dt_s);
    vel_dot_ += alpha * ((est.velocity_ned_m_s - last_velocity_) / dt_s - vel_dot_);
  }
  last_velocity_ = est.velocity_ned_m_s;
  have_last_ = true;

  const Eigen::Vector3d kp(c.vel_xy_p, c.vel_xy_p, c.vel_z_p);
  const Eigen::Vector3d ki(c.vel_xy_i, c.vel_xy_i, c.vel_z_i);
  const Eigen::Vector3d kd(c.vel_xy_d, c.vel_xy_d, c.vel_z_d);
  const Eigen::Vector3d e_v = vel_sp - est.velocity_ned_m_s;
  const Eigen::Vector3d ff =
      ref.acceleration_valid ? ref.acceleration_ned_m_s2 : Eigen::Vector3d::Zero();
  // D acts on the velocity error's rate, whose reference part is the feedforward acceleration.
  // PX4's -kd * vel_dot damps the demanded acceleration too: on a 2 m/s^2 ramp it took 0.35 of
  // it back, the vehicle fell behind, and the integrator that caught up overshot each corner.
  const Eigen::Vector3d raw =
      kp.cwiseProduct(e_v) + integral_ + kd.cwiseProduct(ff - vel_dot_) + ff;

  Eigen::Vector3d acc = raw;
  acc.z() = std::clamp(acc.z(), -c.accel_z_up_max_m_s2, c.accel_z_down_max_m_s2);
  acc.head<2>() = limit_norm(acc.head<2>(), std::max(accel_xy_max, 0.0));

  const Eigen::Vector3d achievable = acc - unallocated_accel_ned;
  for (int i = 0; i < 3; ++i) {
    const double back = kp[i] > 0.0 ? (achievable[i] - raw[i]) / kp[i] : 0.0;
    integral_[i] += ki[i] * (e_v[i] + back) * dt_s;
    integral_[i] = std::clamp(integral_[i], -c.vel_integrator_max_m_s2, c.vel_integrator_max_m_s2);
  }
  return acc;
}

}  // namespace omni::controller
