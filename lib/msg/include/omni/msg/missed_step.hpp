#ifndef OMNI_MSG_MISSED_STEP_HPP
#define OMNI_MSG_MISSED_STEP_HPP

#include <cstdint>

namespace omni::msg {

// Whether a lockstep stage is to answer a sample from a source it does not follow (a second
// controller's wrench, a second estimator's state). The HAL flies the first answer to its step, so
// answering one the followed source also answers makes the flight depend on which came first:
// timing, not the seed. Only a step the followed source never answered and the HAL gave up on
// (its step timeout; it says a step again every few ms before that) shows the followed source is
// gone: the other's samples are then answered, so that a source swapped in keeps the HAL stepping.
// A step the followed source answered before the other's sample came is no such step, whatever
// the order of the two streams' next samples. Stamps compare only on one clock: on a clock the
// followed source has not answered on (a HAL swapped in), it has answered no step yet.
class MissedStep {
 public:
  // The followed source's sample, of HAL clock `clock_id`, stamped `stamp_ns`.
  void followed(std::uint32_t clock_id, std::uint64_t stamp_ns) {
    clock_id_ = clock_id;
    followed_ns_ = stamp_ns;
    unanswered_clock_id_ = clock_id;
    unanswered_ns_ = 0;
  }
  // The other source's sample; true when it is to be answered. Only followed() moves what the
  // followed source answered: a stale sample of another clock in between must not forget it.
  bool other(std::uint32_t clock_id, std::uint64_t stamp_ns) {
    const std::uint64_t answered_ns = clock_id == clock_id_ ? followed_ns_ : 0;
    if (clock_id != unanswered_clock_id_) {
      unanswered_clock_id_ = clock_id;
      unanswered_ns_ = 0;
    }
    if (unanswered_ns_ != 0 && stamp_ns > unanswered_ns_) return true;
    if (stamp_ns > answered_ns && unanswered_ns_ == 0) unanswered_ns_ = stamp_ns;
    return false;
  }

 private:
  std::uint32_t clock_id_ = 0;
  std::uint64_t followed_ns_ = 0;
  std::uint32_t unanswered_clock_id_ = 0;
  std::uint64_t unanswered_ns_ = 0;  // a step the followed source had not answered (0: none)
};

}  // namespace omni::msg

#endif  // OMNI_MSG_MISSED_STEP_HPP
