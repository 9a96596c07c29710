#ifndef OMNI_FLY_REPEAT_FILTER_HPP
#define OMNI_FLY_REPEAT_FILTER_HPP

#include <cstdint>

#include "omni/msg/header.hpp"
#include "omni/msg/stamp_rules.hpp"

namespace omni::fly {

// For one topic with one writer: a lockstep HAL says an unanswered step again, and every stage
// answers with its first answer, so a recorder hears those samples twice. A repeat carries
// nothing new, and kept it would weigh its step twice in the metrics, in one run and not in the
// next. Not for topics with several writers (acks, health), whose headers may coincide.
class RepeatFilter {
 public:
  // True when `hdr` is the sample heard just before, said again.
  bool repeat(const msg::StampHeader& hdr) {
    if (have_last_ && msg::same_sample(hdr, last_)) {
      ++repeats_;
      return true;
    }
    have_last_ = true;
    last_ = hdr;
    return false;
  }
  std::uint64_t repeats() const { return repeats_; }

 private:
  bool have_last_ = false;
  msg::StampHeader last_{};
  std::uint64_t repeats_ = 0;
};

}  // namespace omni::fly

#endif  // OMNI_FLY_REPEAT_FILTER_HPP
