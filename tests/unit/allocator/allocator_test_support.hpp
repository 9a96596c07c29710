#ifndef OMNI_TESTS_ALLOCATOR_TEST_SUPPORT_HPP
#define OMNI_TESTS_ALLOCATOR_TEST_SUPPORT_HPP

#include <cmath>
#include <random>
#include <string>

#include "omni/allocator/allocation_model.hpp"
#include "omni/model/physical_constants.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::allocator::testing {

inline model::VehicleSpec vehicle(const char* file) {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) + "/deploy/vehicles/" + file);
}
inline model::VehicleSpec x500() {
  return vehicle("x500-gimbal.yaml");
}
inline model::VehicleSpec hexa() {
  return vehicle("hexa-gimbal.yaml");
}

inline model::WrenchVector hover(const AllocationModel& m) {
  model::WrenchVector v = model::WrenchVector::Zero();
  v(kFz) = -m.mass_kg() * model::kStandardGravity_m_s2;
  return v;
}

inline double max_abs(const model::WrenchVector& v) {
  return v.cwiseAbs().maxCoeff();
}

// The exact limits of DESIGN §6, checked without the allocators' own constraint rows.
inline bool within_exact_limits(const AllocationModel& m, const RotorSetpoints& r,
                                double tol = 1e-9) {
  for (int i = 0; i < m.rotor_count(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RotorLimits& lim = m.limits(i);
    const double t = r.thrust_n[k];
    const double b = r.tilt_rad[k];
    if (!std::isfinite(t) || !std::isfinite(b)) return false;
    if (t > lim.thrust_max_n + tol || t * std::cos(b) < lim.thrust_min_n - tol) return false;
    if (b > lim.tilt_max_rad + tol || b < lim.tilt_min_rad - tol) return false;
  }
  return true;
}

inline msg::WrenchSetpoint wrench_msg(const model::WrenchVector& v, std::uint64_t k,
                                      std::uint64_t period_ns = 4'000'000,
                                      std::uint8_t mode = msg::CONTROL_MODE_OMNI) {
  msg::WrenchSetpoint w;
  w.hdr = {k * period_ns, k * period_ns, k, 7};
  for (int a = 0; a < 3; ++a) {
    w.torque_frd_nm[a] = v(a);
    w.force_frd_n[a] = v(3 + a);
  }
  w.control_mode = mode;
  w.status = msg::WRENCH_ACTIVE;
  w.armed = true;
  return w;
}

}  // namespace omni::allocator::testing

#endif
