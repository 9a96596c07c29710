#include "omni/allocator/allocation_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "omni/model/effectiveness_matrix.hpp"

namespace omni::allocator {

AllocationModel::AllocationModel(const model::VehicleSpec& vehicle)
    : rotor_count_(static_cast<int>(vehicle.rotors.size())), mass_kg_(vehicle.mass_kg) {
  if (rotor_count_ < model::kMinRotors || rotor_count_ > kMaxRotors) {
    throw std::invalid_argument("allocator: the vehicle has " + std::to_string(rotor_count_) +
                                " rotors, the allocators take 4 to 8");
  }
  // Torques about the centre of mass: that is the point the attitude dynamics turn about, so
  // it is what a controller's torque demand means.
  b_ = model::effectiveness_matrix(vehicle, {.lateral_drag = model::LateralDragTorque::kInclude,
                                             .moment_reference_frd_m = vehicle.com_offset_frd_m});
  for (int i = 0; i < rotor_count_; ++i) {
    const model::RotorSpec& r = vehicle.rotors[static_cast<std::size_t>(i)];
    limits_[static_cast<std::size_t>(i)] = {r.thrust_min_n, r.thrust_max_n, r.tilt_min_rad,
                                            r.tilt_max_rad, r.k_T_n_per_rad2_s2};
  }
}

void AllocationModel::inputs(const RotorSetpoints& rotors, InputVector& u) const {
  u.resize(input_count());
  for (int i = 0; i < rotor_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    u(2 * i) = rotors.thrust_n[k] * std::sin(rotors.tilt_rad[k]);
    u(2 * i + 1) = rotors.thrust_n[k] * std::cos(rotors.tilt_rad[k]);
  }
}

void AllocationModel::rotors_from_inputs(const InputVector& u, RotorSetpoints& rotors) const {
  rotors.rotor_count = rotor_count_;
  for (int i = 0; i < rotor_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double lat = u(2 * i);
    const double ver = u(2 * i + 1);
    rotors.thrust_n[k] = std::hypot(lat, ver);
    rotors.tilt_rad[k] = rotors.thrust_n[k] > 0.0 ? std::atan2(lat, ver) : 0.0;
  }
}

bool AllocationModel::enforce_limits(RotorSetpoints& rotors) const {
  bool finite = true;
  rotors.rotor_count = rotor_count_;
  for (int i = 0; i < rotor_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RotorLimits& lim = limits_[k];
    if (!std::isfinite(rotors.thrust_n[k]) || !std::isfinite(rotors.tilt_rad[k])) {
      finite = false;
      rotors.met_non_finite = true;
      rotors.thrust_n[k] = lim.thrust_min_n;
      rotors.tilt_rad[k] = 0.0;
    }
    rotors.thrust_n[k] = std::clamp(rotors.thrust_n[k], lim.thrust_min_n, lim.thrust_max_n);
    rotors.tilt_rad[k] = std::clamp(rotors.tilt_rad[k], lim.tilt_min_rad, lim.tilt_max_rad);
  }
  return finite;
}

model::WrenchVector AllocationModel::wrench(const RotorSetpoints& rotors) const {
  InputVector u;
  inputs(rotors, u);
  return b_ * u;
}

}  // namespace omni::allocator
