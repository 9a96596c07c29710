#ifndef OMNI_MSG_CLOCK_HANDOVER_HPP
#define OMNI_MSG_CLOCK_HANDOVER_HPP

#include <cstdint>

namespace omni::msg {

// Whether a sample on a clock_id other than the one a stage follows comes from a HAL that took
// over (the one before it fell silent) or from a second HAL speaking beside it. A new clock is
// taken once a run of its samples, with none on the followed clock among them, is both `needed`
// long and `min_span_ns` wide by its own stamps. Two HALs on one domain interleave, so neither
// gets that run, and the stage stays on the first: following each in turn restarts the
// estimator's filter at every switch, and a disarmed HAL's status would disarm the flying one's
// controller. The width outlasts a HAL's own stalls (hal-sim catches up to 50 steps at once
// after one): a burst of the second HAL's samples while the first stands still is not a run of
// that width. The rule reads samples and their stamps, never the wall clock.
class ClockHandover {
 public:
  enum class Verdict { kFollowed, kTakeOver, kWaiting };

  ClockHandover(std::uint32_t needed, std::uint64_t min_span_ns)
      : needed_(needed < 1 ? 1 : needed), min_span_ns_(min_span_ns) {}

  // kTakeOver for every sample of the run from the one that completes it, until the caller
  // follows the new clock (or a sample of the followed one ends the run).
  Verdict judge(std::uint32_t followed, std::uint32_t clock_id, std::uint64_t stamp_ns) {
    if (clock_id == followed) {
      run_ = 0;
      return Verdict::kFollowed;
    }
    if (clock_id != candidate_ || run_ == 0) {
      candidate_ = clock_id;
      run_ = 0;
      first_ns_ = 0;
    }
    ++run_;
    // Stamp 0 is none yet (hal-px4's first status, before PX4's first sample): the width counts
    // from the run's first stamp there is.
    if (first_ns_ == 0) first_ns_ = stamp_ns;
    const bool wide = stamp_ns >= first_ns_ && stamp_ns - first_ns_ >= min_span_ns_;
    return run_ >= needed_ && wide ? Verdict::kTakeOver : Verdict::kWaiting;
  }

  std::uint32_t needed() const { return needed_; }

 private:
  std::uint32_t needed_;
  std::uint64_t min_span_ns_;
  std::uint32_t candidate_ = 0;
  std::uint32_t run_ = 0;
  std::uint64_t first_ns_ = 0;
};

}  // namespace omni::msg

#endif  // OMNI_MSG_CLOCK_HANDOVER_HPP
