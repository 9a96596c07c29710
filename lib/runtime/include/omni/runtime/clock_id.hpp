#ifndef OMNI_RUNTIME_CLOCK_ID_HPP
#define OMNI_RUNTIME_CLOCK_ID_HPP

#include <cstdint>
#include <random>

namespace omni::runtime {

// A new time base per HAL start (DESIGN.md §2), so consumers reset instead of rejecting
// stamps. Never 0, which headers use for "no clock".
inline std::uint32_t fresh_clock_id() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = rd();
  return id;
}

// Where a lockstep simulation's stamps start: sim time t is stamp kLockstepEpochNs + t. Not
// 0, which headers use for "no stamp"; fixed, so a scripted flight can name a sim time by stamp.
inline constexpr std::uint64_t kLockstepEpochNs = 1'000'000'000ULL;

}  // namespace omni::runtime

#endif
