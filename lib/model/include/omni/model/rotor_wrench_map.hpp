#pragma once

// The exact forward map from per-rotor (thrust, tilt) to the body wrench about the body origin.
//
// Method, per rotor i (DESIGN §6): f_i = T_i n_i(beta_i) and
//     tau_i = r_i x f_i - s_i (k_Q/k_T) f_i,
// i.e. the drag torque acts about the tilted rotor axis with the sign of the spin. With
// LateralDragTorque::kExclude only the vertical part of the drag torque is kept,
// -s_i (k_Q/k_T) T_i cos(beta_i) (-e_z), as in the paper. Nothing is linearised: this is the
// model the simulator applies, and the one effectiveness_matrix() is checked against.
//
// Limits: the thrust given is what the rotor produces (after any actuator lag, saturation or
// tilt thrust loss, see actuator_model.hpp); no rotor-rotor interference, no blade flapping,
// no gyroscopic torque from tilting a spinning rotor, and the drag torque is a fixed fraction
// of thrust. The torque is about the body origin; Wrench::about_point() moves it to the CoM.

#include <vector>

#include <Eigen/Core>

#include "omni/model/lateral_drag_torque.hpp"
#include "omni/model/rotor_geometry.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/model/wrench.hpp"

namespace omni::model {

// One rotor's force and torque about the body origin.
Wrench rotor_wrench(const RotorGeometry& rotor, double thrust_n, double tilt_rad,
                    LateralDragTorque lateral_drag);

class RotorWrenchMap {
 public:
  explicit RotorWrenchMap(const VehicleSpec& vehicle,
                          LateralDragTorque lateral_drag = LateralDragTorque::kInclude);

  int rotor_count() const { return static_cast<int>(rotors_.size()); }
  const RotorGeometry& rotor(int index) const {
    return rotors_.at(static_cast<std::size_t>(index));
  }
  LateralDragTorque lateral_drag() const { return lateral_drag_; }

  // Sum over all rotors. Both arrays hold rotor_count() entries, in the file's rotor order;
  // throws std::invalid_argument otherwise. Allocates nothing.
  Wrench wrench(const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                const Eigen::Ref<const Eigen::VectorXd>& tilt_rad) const;

 private:
  std::vector<RotorGeometry> rotors_;
  LateralDragTorque lateral_drag_;
};

}  // namespace omni::model
