#include "omni/model/rotor_geometry.hpp"

#include <cmath>

namespace omni::model {
namespace {

Eigen::Vector3d horizontal_unit_axis(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d horizontal(axis.x(), axis.y(), 0.0);
  const double norm = horizontal.norm();
  // A RotorSpec built by hand may carry a degenerate axis; keep the default instead of NaN.
  return norm > 0.0 ? Eigen::Vector3d(horizontal / norm) : Eigen::Vector3d::UnitX();
}

}  // namespace

RotorGeometry RotorGeometry::from_spec(const RotorSpec& rotor) {
  RotorGeometry geometry;
  geometry.position_frd_m = rotor.position_frd_m;
  geometry.tilt_axis_frd = horizontal_unit_axis(rotor.tilt_axis_frd);
  geometry.tangential_frd = Eigen::Vector3d::UnitZ().cross(geometry.tilt_axis_frd);
  geometry.spin = rotor.spin >= 0 ? 1.0 : -1.0;
  geometry.k_Q_over_k_T_m = rotor.k_Q_over_k_T_m;
  return geometry;
}

Eigen::Vector3d RotorGeometry::thrust_direction_frd(double tilt_rad) const {
  return std::cos(tilt_rad) * neutral_thrust_direction_frd() + std::sin(tilt_rad) * tangential_frd;
}

Eigen::Vector3d tangential_axis_frd(const RotorSpec& rotor) {
  return RotorGeometry::from_spec(rotor).tangential_frd;
}

Eigen::Vector3d thrust_direction_frd(const RotorSpec& rotor, double tilt_rad) {
  return RotorGeometry::from_spec(rotor).thrust_direction_frd(tilt_rad);
}

}  // namespace omni::model
