#include "omni/model/effectiveness_matrix.hpp"

#include "omni/model/rotor_force_split.hpp"
#include "omni/model/rotor_geometry.hpp"

namespace omni::model {
namespace {

// The [tau; f] column of a unit force along direction_frd applied at rotor.
Eigen::Matrix<double, 6, 1> unit_force_column(const RotorGeometry& rotor,
                                              const Eigen::Vector3d& direction_frd,
                                              const Eigen::Vector3d& moment_reference_frd_m,
                                              bool with_drag_torque) {
  Eigen::Matrix<double, 6, 1> column;
  Eigen::Vector3d torque = (rotor.position_frd_m - moment_reference_frd_m).cross(direction_frd);
  if (with_drag_torque) torque -= rotor.spin * rotor.k_Q_over_k_T_m * direction_frd;
  column << torque, direction_frd;
  return column;
}

}  // namespace

EffectivenessMatrix effectiveness_matrix(const VehicleSpec& vehicle,
                                         const EffectivenessOptions& options) {
  const int n = static_cast<int>(vehicle.rotors.size());
  EffectivenessMatrix b(6, 2 * n);
  const bool lateral_drag = options.lateral_drag == LateralDragTorque::kInclude;
  for (int i = 0; i < n; ++i) {
    const RotorGeometry rotor =
        RotorGeometry::from_spec(vehicle.rotors[static_cast<std::size_t>(i)]);
    b.col(lateral_index(i)) = unit_force_column(rotor, rotor.tangential_frd,
                                                options.moment_reference_frd_m, lateral_drag);
    b.col(vertical_index(i)) = unit_force_column(rotor, neutral_thrust_direction_frd(),
                                                 options.moment_reference_frd_m, true);
  }
  return b;
}

}  // namespace omni::model
