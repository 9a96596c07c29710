#ifndef OMNI_MSG_CLOCK_HANDOVER_HPP
#define OMNI_MSG_CLOCK_HANDOVER_HPP

#include <cstdint>

namespace omni::msg {

// Whether a sample on a clock_id other than the one a stage follows comes from a HAL that took
// over (the one before it fell silent) or from a second HAL speaking beside it. A new clock is
// taken once `needed` of its samples came in a row, with none on the followed clock among them.
// Two HALs on one domain interleave, so neither ever gets that run, and the stage stays on the
// first: following each in turn restarts the estimator's filter at every switch, and a disarmed
// HAL's status would disarm the flying one's controller. The rule counts samples, not wall time,
// so a lockstep run takes a swapped-in HAL at the same sample every time.
class ClockHandover {
 public:
  enum class Verdict { kFollowed, kTakeOver, kWaiting };

  explicit ClockHandover(std::uint32_t needed) : needed_(needed < 1 ? 1 : needed) {}

  Verdict judge(std::uint32_t followed, std::uint32_t clock_id) {
    if (clock_id == followed) {
      run_ = 0;
      return Verdict::kFollowed;
    }
    if (clock_id != candidate_ || run_ == 0) {
      candidate_ = clock_id;
      run_ = 0;
    }
    if (++run_ < needed_) return Verdict::kWaiting;
    run_ = 0;
    return Verdict::kTakeOver;
  }

  std::uint32_t needed() const { return needed_; }

 private:
  std::uint32_t needed_;
  std::uint32_t candidate_ = 0;
  std::uint32_t run_ = 0;
};

}  // namespace omni::msg

#endif  // OMNI_MSG_CLOCK_HANDOVER_HPP
