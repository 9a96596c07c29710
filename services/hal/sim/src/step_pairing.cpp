#include "omni/hal_sim/step_pairing.hpp"

namespace omni::hal_sim {

StepPairing::StepPairing(std::chrono::nanoseconds timeout, std::uint32_t fallback_after)
    : timeout_(timeout), fallback_after_(fallback_after) {}

void StepPairing::await(std::uint64_t imu_stamp_ns, WallClock::time_point now) {
  await(imu_stamp_ns, now, timeout_);
}

void StepPairing::await(std::uint64_t imu_stamp_ns, WallClock::time_point now,
                        std::chrono::nanoseconds timeout) {
  awaited_ns_ = imu_stamp_ns;
  deadline_ = now + timeout;
  state_ = State::kWaiting;
}

bool StepPairing::answer(std::uint64_t origin_ns) {
  if (state_ != State::kWaiting || origin_ns != awaited_ns_) return false;
  state_ = State::kAnswered;
  consecutive_ = 0;
  return true;
}

StepPairing::State StepPairing::poll(WallClock::time_point now) {
  if (state_ == State::kWaiting && now >= deadline_) {
    state_ = State::kMissed;
    ++missed_;
    ++consecutive_;
    return State::kMissed;
  }
  if (state_ == State::kMissed) return State::kIdle;  // reported once
  return state_;
}

}  // namespace omni::hal_sim
