#include "omni/model/rotor_wrench_map.hpp"

#include <cmath>
#include <stdexcept>

namespace omni::model {

Wrench rotor_wrench(const RotorGeometry& rotor, double thrust_n, double tilt_rad,
                    LateralDragTorque lateral_drag) {
  const double lateral_n = thrust_n * std::sin(tilt_rad);
  const double vertical_n = thrust_n * std::cos(tilt_rad);
  const Eigen::Vector3d vertical_force_frd_n = vertical_n * neutral_thrust_direction_frd();
  Wrench w;
  w.force_frd_n = lateral_n * rotor.tangential_frd + vertical_force_frd_n;
  const Eigen::Vector3d& drag_lever =
      lateral_drag == LateralDragTorque::kInclude ? w.force_frd_n : vertical_force_frd_n;
  w.torque_frd_nm =
      rotor.position_frd_m.cross(w.force_frd_n) - rotor.spin * rotor.k_Q_over_k_T_m * drag_lever;
  return w;
}

RotorWrenchMap::RotorWrenchMap(const VehicleSpec& vehicle, LateralDragTorque lateral_drag)
    : lateral_drag_(lateral_drag) {
  rotors_.reserve(vehicle.rotors.size());
  for (const RotorSpec& rotor : vehicle.rotors) rotors_.push_back(RotorGeometry::from_spec(rotor));
}

Wrench RotorWrenchMap::wrench(const Eigen::Ref<const Eigen::VectorXd>& thrust_n,
                              const Eigen::Ref<const Eigen::VectorXd>& tilt_rad) const {
  if (thrust_n.size() != rotor_count() || tilt_rad.size() != rotor_count()) {
    throw std::invalid_argument("RotorWrenchMap::wrench: thrust and tilt need one entry a rotor");
  }
  Wrench total;
  for (int i = 0; i < rotor_count(); ++i) {
    const Wrench w =
        rotor_wrench(rotors_[static_cast<std::size_t>(i)], thrust_n[i], tilt_rad[i], lateral_drag_);
    total.force_frd_n += w.force_frd_n;
    total.torque_frd_nm += w.torque_frd_nm;
  }
  return total;
}

}  // namespace omni::model
