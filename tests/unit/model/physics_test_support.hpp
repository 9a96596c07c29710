#pragma once

// Shared by the geometry, effectiveness, dynamics and simulator tests: the deployed vehicles.

#include <cstdio>
#include <string>

#include <Eigen/Core>

#include "omni/model/rigid_body_state.hpp"
#include "omni/model/vehicle.hpp"
#include "vehicle_test_support.hpp"

namespace omni::model::testing {

inline const VehicleSpec& x500() {
  static const VehicleSpec vehicle =
      load_vehicle_file(source_path("deploy/vehicles/x500-gimbal.yaml"));
  return vehicle;
}

inline const VehicleSpec& hexa() {
  static const VehicleSpec vehicle =
      load_vehicle_file(source_path("deploy/vehicles/hexa-gimbal.yaml"));
  return vehicle;
}

inline Eigen::VectorXd constant(const VehicleSpec& vehicle, double value) {
  return Eigen::VectorXd::Constant(static_cast<Eigen::Index>(vehicle.rotors.size()), value);
}

// A figure for RecordProperty, with the digits std::to_string drops.
inline std::string figure(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

// A vehicle at rest, level, at this position.
inline RigidBodyState at(const Eigen::Vector3d& position_ned_m) {
  RigidBodyState state;
  state.position_ned_m = position_ned_m;
  return state;
}

}  // namespace omni::model::testing
