#include "config_checks.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace omni::hal_sim::config_checks {

std::string format(const char* fmt, ...) {
  char buffer[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return std::string(buffer);
}

std::string first_error(std::initializer_list<std::string> results) {
  for (const std::string& result : results) {
    if (!result.empty()) return result;
  }
  return {};
}

std::string finite_positive(const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return {};
  return format("%s: must be finite and > 0 (got %g)", field, value);
}

std::string finite_non_negative(const char* field, double value) {
  if (std::isfinite(value) && value >= 0.0) return {};
  return format("%s: must be finite and >= 0 (got %g)", field, value);
}

std::string probability(const char* field, double value) {
  if (value >= 0.0 && value <= 1.0) return {};  // false for NaN too
  return format("%s: must be a probability in [0, 1] (got %g)", field, value);
}

std::string finite_vector(const char* field, const Eigen::Vector3d& value) {
  if (value.allFinite()) return {};
  return format("%s: must be finite (got %g, %g, %g)", field, value.x(), value.y(), value.z());
}

}  // namespace omni::hal_sim::config_checks
