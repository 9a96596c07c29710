#ifndef OMNI_CONTROLLER_VEHICLE_LIMITS_HPP
#define OMNI_CONTROLLER_VEHICLE_LIMITS_HPP

// What the control laws need to know about the vehicle, derived once from
// its file (lib/model) so no mass, inertia or thrust is a constant in code.

#include <Eigen/Core>

#include "omni/model/vehicle.hpp"

namespace omni::controller {

struct VehicleLimits {
  double mass_kg = 0.0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Identity();
  double hover_thrust_n = 0.0;    // total, m g
  double collective_min_n = 0.0;  // sum of thrust_min_n
  double collective_max_n = 0.0;  // sum of thrust_max_n
  // The torque that a normalised rate-controller output of 1 stands for, per
  // body axis, N m: half of every rotor's T_max applied differentially through
  // the vertical columns of B (DESIGN.md §7: about 4.6 N m on the X500's roll).
  // That is the authority PX4's rate gains are tuned against on a quad.
  Eigen::Vector3d torque_authority_nm = Eigen::Vector3d::Zero();
  // Lateral acceleration the rotors can give at level attitude with the
  // vertical thrust evenly spread at hover and every tilt at its limit, in the
  // weakest horizontal direction, m/s^2. An estimate of the allocator's
  // envelope; omni mode must not ask for more.
  double level_lateral_accel_m_s2 = 0.0;
};

VehicleLimits derive_limits(const model::VehicleSpec& vehicle);

}  // namespace omni::controller

#endif
