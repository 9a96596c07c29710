#include "omni/allocator/lateral_envelope.hpp"

#include <cmath>

#include "omni/model/physical_constants.hpp"

namespace omni::allocator {

namespace {
model::WrenchVector hover_with_lateral(const AllocationModel& model, double accel, double dir) {
  const double m = model.mass_kg();
  model::WrenchVector v;
  v << 0.0, 0.0, 0.0, m * accel * std::cos(dir), m * accel * std::sin(dir),
      -m * model::kStandardGravity_m_s2;
  return v;
}
}  // namespace

bool reproduces(Allocator& allocator, const AllocationModel& model, const model::WrenchVector& v,
                double rel_tol) {
  RotorSetpoints rotors;
  allocator.allocate(v, rotors);
  const double miss = (model.wrench(rotors) - v).cwiseAbs().maxCoeff();
  return miss <= rel_tol * v.cwiseAbs().maxCoeff();
}

double attainable_lateral_accel_m_s2(Allocator& allocator, const AllocationModel& model,
                                     double direction_rad, double rel_tol) {
  const auto ok = [&](double a) {
    return reproduces(allocator, model, hover_with_lateral(model, a, direction_rad), rel_tol);
  };
  if (!ok(0.0)) return 0.0;
  double lo = 0.0;
  double hi = 1.0;
  while (ok(hi)) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e3) return lo;  // no real vehicle gets here; stop rather than loop
  }
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace omni::allocator
