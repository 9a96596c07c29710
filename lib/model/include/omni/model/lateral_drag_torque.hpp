#pragma once

// Whether a tilted rotor's drag torque keeps its component in the body x-y plane.
//
// The drag torque acts about the tilted rotor axis: -s_i (k_Q/k_T) f_i with
// f_i = lat_i t_i + ver_i (-e_z). Its vertical part is the familiar yaw torque; its lateral
// part -s_i (k_Q/k_T) lat_i t_i is a roll/pitch torque the paper drops from its B (§III).
// The physics is kInclude; kExclude exists to reproduce the paper and to let an allocator run
// on the paper's simplified matrix.

namespace omni::model {

enum class LateralDragTorque {
  kInclude,
  kExclude,
};

}  // namespace omni::model
