#ifndef OMNI_MSG_REPEAT_FILTER_HPP
#define OMNI_MSG_REPEAT_FILTER_HPP

#include <cstdint>

#include "omni/msg/header.hpp"
#include "omni/msg/stamp_rules.hpp"

namespace omni::msg {

// One writer's samples as a reader hears them: a lockstep HAL says an unanswered step again, and
// every stage answers with its first answer (docs/ARCHITECTURE.md, "A lockstep step is said
// again"). A stage takes a repeat as nothing new, a recorder keeps it out of the recording (it
// would weigh its step twice in the metrics, in one run and not the next). Not for topics with
// several writers (acks, health), whose headers may coincide.
class RepeatFilter {
 public:
  // True when `hdr` is the sample heard just before, said again.
  bool repeat(const StampHeader& hdr) {
    if (have_last_ && same_sample(hdr, last_)) {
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
  StampHeader last_{};
  std::uint64_t repeats_ = 0;
};

}  // namespace omni::msg

#endif  // OMNI_MSG_REPEAT_FILTER_HPP
