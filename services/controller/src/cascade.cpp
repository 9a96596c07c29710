#include "omni/controller/cascade.hpp"

#include <algorithm>
#include <cmath>

#include "omni/model/physical_constants.hpp"
#include "omni/msg/trajectory_setpoint.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::controller {

namespace {

const Eigen::Vector3d kGravity(0.0, 0.0, model::kStandardGravity_m_s2);

// Keeps the thrust vector within tilt_max of vertical by shortening its
// horizontal part; the vertical part, which holds altitude, is kept.
Eigen::Vector3d limit_tilt(const Eigen::Vector3d& f, double tilt_max) {
  const double up = std::max(-f.z(), 0.0);
  const double h_max = up * std::tan(tilt_max);
  const double h = f.head<2>().norm();
  Eigen::Vector3d out = f;
  if (h > h_max && h > 0.0) out.head<2>() *= h_max / h;
  return out;
}

}  // namespace

void Cascade::reset() {
  position_.reset();
  rate_.reset();
  out_ = CascadeOutput{};
}

double Cascade::omni_accel_xy_max(const ControllerConfig& c) const {
  return std::min(c.omni_accel_xy_max_m_s2, limits_.level_lateral_accel_m_s2);
}

const CascadeOutput& Cascade::update(const ControllerConfig& c, std::uint8_t control_mode,
                                     const Reference& ref, const Estimate& est, double dt_s,
                                     const AllocatorFeedback& feedback) {
  const double m = limits_.mass_kg;
  const bool omni = control_mode == msg::CONTROL_MODE_OMNI;
  const bool tilting = !omni || ref.attitude_mode == msg::ATTITUDE_MIN_TILT;
  const double xy_max =
      tilting ? model::kStandardGravity_m_s2 * std::tan(c.tilt_max_rad) : omni_accel_xy_max(c);

  const Eigen::Vector3d unallocated_accel = est.attitude * feedback.unallocated_force_frd_n / m;
  out_.accel_sp_ned = position_.update(c, ref, est, dt_s, xy_max, unallocated_accel);
  Eigen::Vector3d f = m * (out_.accel_sp_ned - kGravity);
  if (tilting) f = limit_tilt(f, c.tilt_max_rad);
  const double norm = f.norm();
  if (norm > limits_.collective_max_n) f *= limits_.collective_max_n / norm;
  out_.force_ned_n = f;

  if (!omni) {
    out_.attitude_sp = attitude_from_thrust(f, ref.yaw_rad);
    const double collective =
        std::clamp(f.norm(), limits_.collective_min_n, limits_.collective_max_n);
    out_.wrench.force_frd_n = Eigen::Vector3d(0.0, 0.0, -collective);
  } else {
    switch (ref.attitude_mode) {
      case msg::ATTITUDE_FIXED:
        out_.attitude_sp = ref.attitude;
        break;
      case msg::ATTITUDE_MIN_TILT: {
        const double lateral = m * omni_accel_xy_max(c);
        const double h = f.head<2>().norm();
        if (h > lateral) {
          Eigen::Vector3d excess = f;
          excess.head<2>() *= (h - lateral) / h;
          out_.attitude_sp = attitude_from_thrust(excess, ref.yaw_rad);
        } else {
          out_.attitude_sp = level_attitude(ref.yaw_rad);
        }
        break;
      }
      default:
        out_.attitude_sp = level_attitude(ref.yaw_rad);
        break;
    }
    out_.wrench.force_frd_n = est.attitude.conjugate() * f;
  }

  out_.rate_sp = attitude_rate_setpoint(c, est.attitude, out_.attitude_sp, ref.yaw_rate_rad_s);
  out_.wrench.torque_frd_nm =
      rate_.update(c, limits_.torque_authority_nm, out_.rate_sp, est.rate_frd_rad_s, dt_s,
                   feedback.unallocated_torque_frd_nm);
  return out_;
}

}  // namespace omni::controller
