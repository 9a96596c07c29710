#include "omni/hal_sim/sensors/frame_clock.hpp"

#include <cmath>

namespace omni::hal_sim {

namespace {

// Step times are accumulated sums (t += dt) and carry rounding error; a slot counts as reached
// this close to it, so 1 ms steps hit every 1 kHz slot instead of every other one by chance.
constexpr double kSlotTolerance_s = 1e-9;

}  // namespace

FrameClock::FrameClock(double rate_hz) : rate_hz_(rate_hz) {}

bool FrameClock::due(double t_s, std::int64_t& slot) {
  const auto reached = static_cast<std::int64_t>(std::floor((t_s + kSlotTolerance_s) * rate_hz_));
  if (!started_) {
    // The first sample is the first slot at or after the first call.
    next_slot_ = static_cast<std::int64_t>(std::ceil((t_s - kSlotTolerance_s) * rate_hz_));
    started_ = true;
  }
  if (reached < next_slot_) return false;
  slot = reached;
  next_slot_ = reached + 1;
  return true;
}

}  // namespace omni::hal_sim
