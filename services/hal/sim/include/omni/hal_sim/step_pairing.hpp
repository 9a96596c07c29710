#ifndef OMNI_HAL_SIM_STEP_PAIRING_HPP
#define OMNI_HAL_SIM_STEP_PAIRING_HPP

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace omni::hal_sim {

// Lockstep (DESIGN.md §5): after publishing the imu of step k the HAL waits
// for the actuator_command whose origin_ns is that imu's stamp, and only then
// integrates. A command that does not come within the wall-clock timeout is
// a missed step: the last command is held, the miss is counted, and after
// `fallback_after` misses in a row the PX4-style fallback is due.
class StepPairing {
 public:
  using WallClock = std::chrono::steady_clock;

  StepPairing(std::chrono::nanoseconds timeout, std::uint32_t fallback_after);

  void await(std::uint64_t imu_stamp_ns, WallClock::time_point now);
  // The same with another timeout for this one step.
  void await(std::uint64_t imu_stamp_ns, WallClock::time_point now,
             std::chrono::nanoseconds timeout);
  // True when the command answers the step being awaited.
  bool answer(std::uint64_t origin_ns);

  enum class State : std::uint8_t { kIdle, kWaiting, kAnswered, kMissed };
  // kWaiting until answered or timed out; kMissed is reported once per step.
  State poll(WallClock::time_point now);
  WallClock::time_point deadline() const { return deadline_; }
  State state() const { return state_; }

  std::uint64_t missed() const { return missed_; }
  std::uint32_t consecutive_missed() const { return consecutive_; }
  bool fallback_due() const { return consecutive_ >= fallback_after_; }

 private:
  std::chrono::nanoseconds timeout_;
  std::uint32_t fallback_after_;
  State state_ = State::kIdle;
  std::uint64_t awaited_ns_ = 0;
  WallClock::time_point deadline_{};
  std::uint64_t missed_ = 0;
  std::uint32_t consecutive_ = 0;
};

// Real time: the HAL steps on the wall clock and the command in force ages.
// Staleness is judged in data time, by the HAL's own step stamp against the
// origin_ns of the last accepted command (DESIGN.md §2), never by reading the
// clock twice.
class CommandWatchdog {
 public:
  explicit CommandWatchdog(std::chrono::nanoseconds limit) : limit_ns_(limit.count()) {}
  void on_command(std::uint64_t origin_ns) {
    // An answer to a sample from before an excused stall must not take the excuse back; one
    // newer than the excuse starts the count afresh.
    if (!seen_ || origin_ns > reference_ns_) {
      reference_ns_ = origin_ns;
      excused_ns_ = 0;
    }
    seen_ = true;
  }
  // The HAL itself stood still for `ns` of data time (its thread was not run, and it is now
  // catching up on the wall clock). Nothing was sent to the pipeline in that stretch, so it
  // could not have answered: the stretch does not count against it. At most one limit in all
  // between answers, so a HAL starved again and again still trips within twice the limit.
  void excuse(std::uint64_t ns) {
    if (!seen_) return;
    const auto room = static_cast<std::uint64_t>(limit_ns_) - excused_ns_;
    const std::uint64_t granted = std::min(ns, room);
    reference_ns_ += granted;
    excused_ns_ += granted;
  }
  // True once the newest command, less any excused stretch, is older than the limit at
  // `now_ns`.
  bool stale(std::uint64_t now_ns) const {
    return seen_ && now_ns > reference_ns_ &&
           now_ns - reference_ns_ > static_cast<std::uint64_t>(limit_ns_);
  }
  // A command is in hand and not yet stale: the pipeline is answering.
  bool fresh(std::uint64_t now_ns) const { return seen_ && !stale(now_ns); }
  void reset() { seen_ = false; }

 private:
  std::int64_t limit_ns_;
  std::uint64_t reference_ns_ = 0;
  std::uint64_t excused_ns_ = 0;
  bool seen_ = false;
};

}  // namespace omni::hal_sim

#endif
