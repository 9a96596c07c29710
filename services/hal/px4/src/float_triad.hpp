#ifndef OMNI_HAL_PX4_FLOAT_TRIAD_HPP
#define OMNI_HAL_PX4_FLOAT_TRIAD_HPP

// PX4's float[3] fields (gyro, accel, position, velocity), judged the same way by the link's
// per-message checks and by its at-connect plausibility test.

#include <array>
#include <cmath>

namespace omni::hal_px4 {

inline bool finite3(const std::array<float, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// In double, so a float's square cannot overflow before the root.
inline double norm3(const std::array<float, 3>& v) {
  return std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
}

}  // namespace omni::hal_px4

#endif
