#pragma once

// Per-rotor unit vectors of a single-axis gimballed rotor, in the body frame (FRD).
//
// Method: the rotor's neutral thrust axis is -e_z (up). A tilt beta is a right-handed rotation
// about the horizontal unit tilt axis a_i (along the arm, from the vehicle file), so by
// Rodrigues' formula, with a_i . e_z = 0,
//     n_i(beta) = cos(beta) (-e_z) + sin(beta) t_i,   t_i = e_z x a_i.
// t_i is the tangential axis: horizontal, perpendicular to the arm, and the direction the thrust
// tips toward for positive tilt (for the X500's front-right rotor it points rear-right).
// Because n_i is linear in (sin beta, cos beta), the rotor force splits exactly into
// lat_i t_i + ver_i (-e_z), which is what makes B exact (DESIGN §6).
//
// Limits: a tilt axis with a vertical component is projected onto the x-y plane here (the
// loader already rejects one), because the split above would no longer be exact. Only the
// tilt axis orientation matters; the gimbal's pivot is taken at the rotor position.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/model/vehicle.hpp"

namespace omni::model {

// -e_z in FRD: the thrust direction of an untilted rotor.
inline Eigen::Vector3d neutral_thrust_direction_frd() {
  return -Eigen::Vector3d::UnitZ();
}

struct RotorGeometry {
  Eigen::Vector3d position_frd_m = Eigen::Vector3d::Zero();   // from the body origin
  Eigen::Vector3d tilt_axis_frd = Eigen::Vector3d::UnitX();   // unit, horizontal
  Eigen::Vector3d tangential_frd = Eigen::Vector3d::UnitY();  // e_z x tilt_axis_frd
  double spin = 1.0;                                          // s_i, +1 ccw seen from above
  double k_Q_over_k_T_m = 0.0;

  static RotorGeometry from_spec(const RotorSpec& rotor);

  // n_i(beta), unit.
  Eigen::Vector3d thrust_direction_frd(double tilt_rad) const;
};

// t_i = e_z x a_i for the rotor's tilt axis (projected to horizontal and normalised).
Eigen::Vector3d tangential_axis_frd(const RotorSpec& rotor);

// n_i(beta) for the rotor, without building a RotorGeometry.
Eigen::Vector3d thrust_direction_frd(const RotorSpec& rotor, double tilt_rad);

}  // namespace omni::model
