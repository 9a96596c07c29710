#pragma once

// The lateral/vertical split of each rotor's force, u = (lat_1, ver_1, ..., lat_N, ver_N),
// and the conversions between u and per-rotor thrust, tilt and speed (DESIGN §6):
//     lat_i = T_i sin(beta_i),  ver_i = T_i cos(beta_i)
//     T_i = hypot(lat_i, ver_i),  beta_i = atan2(lat_i, ver_i),  Omega_i = sqrt(T_i / k_T)
//
// Limits: the conversions are exact inverses for T_i > 0 and |beta_i| < pi; a rotor with
// T_i = 0 comes back with beta_i = 0. Nothing here clamps to the actuator limits: a u from a
// pseudo-inverse can ask for ver_i < 0 (beta beyond 90 degrees) or T_i > T_max, and gets it.
// Outputs are resized to fit, which allocates only when their size changes.

#include <Eigen/Core>

#include "omni/model/vehicle.hpp"

namespace omni::model {

constexpr Eigen::Index lateral_index(int rotor) {
  return 2 * static_cast<Eigen::Index>(rotor);
}
constexpr Eigen::Index vertical_index(int rotor) {
  return lateral_index(rotor) + 1;
}

// thrust_n and tilt_rad of equal length N; u gets 2N entries.
void u_from_rotors(const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                   const Eigen::Ref<const Eigen::VectorXd>& tilt_rad, Eigen::VectorXd& u);

// u of even length 2N; thrust_n and tilt_rad get N entries.
void rotors_from_u(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::VectorXd& thrust_n,
                   Eigen::VectorXd& tilt_rad);

// Omega = sqrt(T / k_T), rad/s; a negative thrust counts as zero.
double rotor_speed_rad_s(const RotorSpec& rotor, double thrust_n);

// The same for every rotor of the vehicle; thrust_n has one entry a rotor.
void rotor_speeds_rad_s(const VehicleSpec& vehicle,
                        const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                        Eigen::VectorXd& speed_rad_s);

}  // namespace omni::model
