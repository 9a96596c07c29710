#include "omni/model/rotor_force_split.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omni::model {

void u_from_rotors(const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                   const Eigen::Ref<const Eigen::VectorXd>& tilt_rad, Eigen::VectorXd& u) {
  if (thrust_n.size() != tilt_rad.size()) {
    throw std::invalid_argument("u_from_rotors: thrust and tilt differ in length");
  }
  const int n = static_cast<int>(thrust_n.size());
  u.resize(2 * thrust_n.size());
  for (int i = 0; i < n; ++i) {
    u[lateral_index(i)] = thrust_n[i] * std::sin(tilt_rad[i]);
    u[vertical_index(i)] = thrust_n[i] * std::cos(tilt_rad[i]);
  }
}

void rotors_from_u(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::VectorXd& thrust_n,
                   Eigen::VectorXd& tilt_rad) {
  if (u.size() % 2 != 0) throw std::invalid_argument("rotors_from_u: u needs 2 entries a rotor");
  const int n = static_cast<int>(u.size() / 2);
  thrust_n.resize(n);
  tilt_rad.resize(n);
  for (int i = 0; i < n; ++i) {
    const double lateral = u[lateral_index(i)];
    const double vertical = u[vertical_index(i)];
    thrust_n[i] = std::hypot(lateral, vertical);
    tilt_rad[i] = std::atan2(lateral, vertical);
  }
}

double rotor_speed_rad_s(const RotorSpec& rotor, double thrust_n) {
  return std::sqrt(std::max(thrust_n, 0.0) / rotor.k_T_n_per_rad2_s2);
}

void rotor_speeds_rad_s(const VehicleSpec& vehicle,
                        const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                        Eigen::VectorXd& speed_rad_s) {
  if (thrust_n.size() != static_cast<Eigen::Index>(vehicle.rotors.size())) {
    throw std::invalid_argument("rotor_speeds_rad_s: thrust needs one entry a rotor");
  }
  speed_rad_s.resize(thrust_n.size());
  for (Eigen::Index i = 0; i < thrust_n.size(); ++i) {
    speed_rad_s[i] = rotor_speed_rad_s(vehicle.rotors[static_cast<std::size_t>(i)], thrust_n[i]);
  }
}

}  // namespace omni::model
