#include "omni/allocator/wrench_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace omni::allocator {

namespace {
constexpr double kAbsurdFactor = 10.0;

bool all_finite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
double norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}
}  // namespace

WrenchCheck::WrenchCheck(const AllocationModel& model) {
  double total_thrust = 0.0;
  double arm = 0.0;
  for (int i = 0; i < model.rotor_count(); ++i) total_thrust += model.limits(i).thrust_max_n;
  for (int c = 0; c < model.input_count(); ++c) {
    arm = std::max(arm, model.effectiveness().col(c).head<3>().norm());
  }
  force_bound_n_ = kAbsurdFactor * total_thrust;
  torque_bound_nm_ = kAbsurdFactor * total_thrust * arm;
}

const char* WrenchCheck::reason_to_reject(const msg::WrenchSetpoint& w) const {
  if (!all_finite(w.force_frd_n)) return "force_frd_n is not finite";
  if (!all_finite(w.torque_frd_nm)) return "torque_frd_nm is not finite";
  if (norm(w.force_frd_n) > force_bound_n_) {
    return "force_frd_n is over ten times what all rotors together can produce";
  }
  if (norm(w.torque_frd_nm) > torque_bound_nm_) {
    return "torque_frd_nm is over ten times what all rotors together can produce";
  }
  if (w.control_mode != msg::CONTROL_MODE_OMNI &&
      w.control_mode != msg::CONTROL_MODE_CONVENTIONAL) {
    return "control_mode is not a CONTROL_MODE_* value";
  }
  if (w.status > msg::WRENCH_KILL) return "status is not a WRENCH_* value";
  return nullptr;
}

}  // namespace omni::allocator
