#pragma once

// The control effectiveness matrix B of a vehicle with single-axis gimballed rotors:
//     v = [tau; f] = B u,   u = (lat_1, ver_1, ..., lat_N, ver_N)   (rotor_force_split.hpp)
//
// Method (the ActuatorEffectiveness half of PX4's split: geometry in, matrix out): with
// f_i = lat_i t_i + ver_i (-e_z) (rotor_geometry.hpp) the force and torque are exactly linear
// in u, so for rotor i
//     column lateral_index(i)  = [ (r_i - p) x t_i   - s_i (k_Q/k_T) t_i ;  t_i  ]
//     column vertical_index(i) = [ (r_i - p) x -e_z  - s_i (k_Q/k_T) -e_z ; -e_z ]
// with p the moment reference point (default the body origin). With
// LateralDragTorque::kExclude the - s_i (k_Q/k_T) t_i term is left out (the paper's B).
// B u equals RotorWrenchMap::wrench() to rounding for any thrust and tilt, not just near hover.
//
// Limits: B knows nothing of T_min/T_max, the tilt range, the servo rate or the motor lag
// (DESIGN §6: the allocator owns those), nor of tilt thrust loss. Any rotor count works;
// with fewer than 4 rotors B has rank < 6.

#include <Eigen/Core>

#include "omni/model/lateral_drag_torque.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::model {

using EffectivenessMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Set fields by name, {.lateral_drag = ...}: positional braces such as {drag, {}} would leave
// the Eigen vector uninitialised (Eigen's default constructor does not zero).
struct EffectivenessOptions {
  LateralDragTorque lateral_drag = LateralDragTorque::kInclude;
  // The torque rows are about this point; e.g. com_offset_frd_m for torques about the CoM.
  Eigen::Vector3d moment_reference_frd_m = Eigen::Vector3d::Zero();
};

// 6 x 2N, columns in the vehicle file's rotor order.
EffectivenessMatrix effectiveness_matrix(const VehicleSpec& vehicle,
                                         const EffectivenessOptions& options = {});

}  // namespace omni::model
