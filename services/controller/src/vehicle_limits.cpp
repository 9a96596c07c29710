#include "omni/controller/vehicle_limits.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "omni/model/effectiveness_matrix.hpp"
#include "omni/model/physical_constants.hpp"
#include "omni/model/rotor_force_split.hpp"

namespace omni::controller {

VehicleLimits derive_limits(const model::VehicleSpec& vehicle) {
  VehicleLimits l;
  l.mass_kg = vehicle.mass_kg;
  l.inertia_kg_m2 = vehicle.inertia_kg_m2;
  l.hover_thrust_n = vehicle.mass_kg * model::kStandardGravity_m_s2;
  const auto b = model::effectiveness_matrix(vehicle);
  const int n = static_cast<int>(vehicle.rotors.size());
  for (int i = 0; i < n; ++i) {
    const auto& r = vehicle.rotors[static_cast<std::size_t>(i)];
    l.collective_min_n += r.thrust_min_n;
    l.collective_max_n += r.thrust_max_n;
    for (int axis = 0; axis < 3; ++axis)
      l.torque_authority_nm[axis] +=
          0.5 * r.thrust_max_n * std::abs(b(axis, model::vertical_index(i)));
  }
  const double per_rotor_vertical = l.hover_thrust_n / std::max(n, 1);
  double weakest = std::numeric_limits<double>::infinity();
  constexpr int kDirections = 72;
  for (int k = 0; k < kDirections; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kDirections;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0.0);
    double force = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto& r = vehicle.rotors[static_cast<std::size_t>(i)];
      const double tilt = std::min(-r.tilt_min_rad, r.tilt_max_rad);
      const Eigen::Vector3d t = b.block<3, 1>(3, model::lateral_index(i));
      force += per_rotor_vertical * std::tan(tilt) * std::abs(t.dot(d));
    }
    weakest = std::min(weakest, force);
  }
  l.level_lateral_accel_m_s2 = n > 0 ? weakest / vehicle.mass_kg : 0.0;
  return l;
}

}  // namespace omni::controller
