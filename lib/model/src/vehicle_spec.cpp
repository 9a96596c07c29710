#include <limits>

#include "omni/model/physical_constants.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::model {

double VehicleSpec::hover_thrust_n() const {
  if (rotors.empty()) return std::numeric_limits<double>::quiet_NaN();
  return mass_kg * kStandardGravity_m_s2 / static_cast<double>(rotors.size());
}

}  // namespace omni::model
