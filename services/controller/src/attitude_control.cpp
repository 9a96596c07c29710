#include "omni/controller/attitude_control.hpp"

#include <algorithm>
#include <cmath>

namespace omni::controller {

Eigen::Quaterniond level_attitude(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

double tilt_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

Eigen::Vector3d attitude_rate_setpoint(const ControllerConfig& c, const Eigen::Quaterniond& q,
                                       const Eigen::Quaterniond& q_sp_in, double yaw_rate_ff) {
  const double yaw_w = c.att_roll_p > 0.0 ? std::clamp(c.att_yaw_p / c.att_roll_p, 0.0, 1.0) : 0.0;
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = q_sp_in * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond qd_red = Eigen::Quaterniond::FromTwoVectors(e_z, e_z_d);
  Eigen::Quaterniond q_sp = q_sp_in;
  if (std::abs(qd_red.x()) > 1.0 - 1e-5 || std::abs(qd_red.y()) > 1.0 - 1e-5) {
    // Body z exactly opposite its setpoint: the reduced attitude is not
    // unique, so use the full setpoint.
    qd_red = q_sp;
  } else {
    qd_red = qd_red * q;
  }
  Eigen::Quaterniond q_mix = qd_red.conjugate() * q_sp;
  if (q_mix.w() < 0.0) q_mix.coeffs() = -q_mix.coeffs();
  const double w = std::clamp(q_mix.w(), -1.0, 1.0);
  const double z = std::clamp(q_mix.z(), -1.0, 1.0);
  q_sp = qd_red * Eigen::Quaterniond(std::cos(yaw_w * std::acos(w)), 0.0, 0.0,
                                     std::sin(yaw_w * std::asin(z)));
  Eigen::Quaterniond q_e = q.conjugate() * q_sp;
  if (q_e.w() < 0.0) q_e.coeffs() = -q_e.coeffs();
  const Eigen::Vector3d e = 2.0 * q_e.vec();
  // Yaw uses the roll gain: the weight above already scaled it.
  Eigen::Vector3d rate(c.att_roll_p * e.x(), c.att_pitch_p * e.y(), c.att_roll_p * e.z());
  rate += (q.conjugate() * Eigen::Vector3d::UnitZ()) * yaw_rate_ff;
  rate.x() = std::clamp(rate.x(), -c.rate_roll_max_rad_s, c.rate_roll_max_rad_s);
  rate.y() = std::clamp(rate.y(), -c.rate_pitch_max_rad_s, c.rate_pitch_max_rad_s);
  rate.z() = std::clamp(rate.z(), -c.rate_yaw_max_rad_s, c.rate_yaw_max_rad_s);
  return rate;
}

}  // namespace omni::controller
