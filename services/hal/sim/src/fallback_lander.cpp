#include "omni/hal_sim/fallback_lander.hpp"

#include <algorithm>
#include <cmath>

#include "omni/model/effectiveness_matrix.hpp"
#include "omni/model/physical_constants.hpp"
#include "omni/model/rotor_force_split.hpp"
#include "omni/model/thrust_attitude.hpp"

namespace omni::hal_sim {

FallbackLander::FallbackLander(const model::VehicleSpec& vehicle, const FallbackLanderOptions& o)
    : vehicle_(vehicle),
      options_(o),
      vertical_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vehicle.rotors.size()))) {
  const model::EffectivenessMatrix b = model::effectiveness_matrix(vehicle);
  const auto n = static_cast<Eigen::Index>(vehicle.rotors.size());
  // Tilts neutral: only the vertical columns act; keep roll, pitch, yaw torque and f_z.
  Eigen::MatrixXd reduced(4, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index col = model::vertical_index(static_cast<int>(i));
    reduced(0, i) = b(0, col);
    reduced(1, i) = b(1, col);
    reduced(2, i) = b(2, col);
    reduced(3, i) = b(5, col);
  }
  inverse_ = reduced.completeOrthogonalDecomposition().pseudoInverse();
}

void FallbackLander::engage(const model::RigidBodyState& truth) {
  hold_position_ned_m_ = truth.position_ned_m;
  hold_yaw_rad_ = model::yaw_of(truth.attitude);
  on_ground_s_ = 0.0;
  engaged_ = true;
  landed_ = false;
}

void FallbackLander::command(const model::RigidBodyState& truth, bool on_ground, double dt_s,
                             model::ActuatorCommand& out) {
  out.tilt_rad.setZero();
  if (!engaged_ || landed_) {
    out.thrust_n.setZero();
    out.armed = false;
    return;
  }
  on_ground_s_ = on_ground ? on_ground_s_ + dt_s : 0.0;
  if (on_ground_s_ >= options_.settle_on_ground_s) {
    landed_ = true;
    out.thrust_n.setZero();
    out.armed = false;
    return;
  }
  const FallbackLanderOptions& o = options_;
  Eigen::Vector3d v_des = Eigen::Vector3d::Zero();
  v_des.head<2>() = o.position_gain_1_s * (hold_position_ned_m_ - truth.position_ned_m).head<2>();
  const double vxy = v_des.head<2>().norm();
  if (vxy > o.max_horizontal_speed_m_s) v_des.head<2>() *= o.max_horizontal_speed_m_s / vxy;
  v_des.z() = o.land_speed_m_s;
  const Eigen::Vector3d dv = v_des - truth.velocity_ned_m_s;
  Eigen::Vector3d accel(o.velocity_gain_xy_1_s * dv.x(), o.velocity_gain_xy_1_s * dv.y(),
                        o.velocity_gain_z_1_s * dv.z());
  // Keep the thrust tilt within the limit by trimming the horizontal demand.
  const double g = model::kStandardGravity_m_s2;
  const double lift = std::max(0.2 * g, g - accel.z());
  const double max_xy = lift * std::tan(o.max_tilt_rad);
  if (accel.head<2>().norm() > max_xy) accel.head<2>() *= max_xy / accel.head<2>().norm();
  const Eigen::Vector3d force_ned = vehicle_.mass_kg * (accel - Eigen::Vector3d(0, 0, g));

  const Eigen::Quaterniond q_des = model::attitude_from_thrust(force_ned, hold_yaw_rad_);
  Eigen::Quaterniond q_err = truth.attitude.conjugate() * q_des;
  if (q_err.w() < 0) q_err.coeffs() *= -1.0;
  const Eigen::Vector3d rate_des = 2.0 * o.attitude_gain_1_s * q_err.vec();
  const Eigen::Vector3d& w = truth.angular_velocity_frd_rad_s;
  const Eigen::Vector3d alpha = o.rate_gain_1_s * (rate_des - w);
  const Eigen::Vector3d torque =
      vehicle_.inertia_kg_m2 * alpha + w.cross(vehicle_.inertia_kg_m2 * w);
  // Collective thrust along the current body z, as PX4 projects it.
  const Eigen::Vector3d body_z = truth.attitude * Eigen::Vector3d::UnitZ();
  const double thrust = std::max(0.0, -force_ned.dot(body_z));

  demand_ << torque, -thrust;
  vertical_.noalias() = inverse_ * demand_;
  for (Eigen::Index i = 0; i < vertical_.size(); ++i) {
    const model::RotorSpec& r = vehicle_.rotors[static_cast<std::size_t>(i)];
    out.thrust_n[i] = std::clamp(vertical_[i], r.thrust_min_n, r.thrust_max_n);
  }
  out.armed = true;
}

}  // namespace omni::hal_sim
