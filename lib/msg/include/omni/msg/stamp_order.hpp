#ifndef OMNI_MSG_STAMP_ORDER_HPP
#define OMNI_MSG_STAMP_ORDER_HPP

#include <cstdint>

namespace omni::msg {

// The order of one stream's stamps, as a stage takes them: each after the one before it (or not
// before it, for streams whose samples may share a stamp), and within `max_lead_ns` of it. A stamp
// further ahead is taken only once the samples after it agree, as a stream that resumed after a
// gap would: one stamp from the far future, taken at its word, would make every later sample look
// as if it went back, and the stage would refuse its whole input on the word of one bad message
// (the allocator then stops answering, and the HAL lands).
class StampOrder {
 public:
  enum class Verdict { kInOrder, kNotAfter, kJumpedAhead };

  static constexpr std::uint64_t kDefaultMaxLeadNs = 1'000'000'000;
  // Samples in order with a jump, the jumping one included, before the jump is taken.
  static constexpr int kConfirmations = 3;

  explicit StampOrder(bool equal_allowed, std::uint64_t max_lead_ns = kDefaultMaxLeadNs)
      : equal_allowed_(equal_allowed), max_lead_ns_(max_lead_ns) {}

  // Judges a stamp against the last one taken; remembers a jump, for the samples after it.
  Verdict judge(std::uint64_t stamp_ns) {
    if (!started_) return Verdict::kInOrder;
    if (stamp_ns < last_ns_ || (!equal_allowed_ && stamp_ns == last_ns_)) return Verdict::kNotAfter;
    if (stamp_ns - last_ns_ <= max_lead_ns_) return Verdict::kInOrder;
    const bool follows_jump = jumps_ > 0 && stamp_ns >= jump_ns_ &&
                              (equal_allowed_ || stamp_ns > jump_ns_) &&
                              stamp_ns - jump_ns_ <= max_lead_ns_;
    jumps_ = follows_jump ? jumps_ + 1 : 1;
    jump_ns_ = stamp_ns;
    return jumps_ >= kConfirmations ? Verdict::kInOrder : Verdict::kJumpedAhead;
  }

  // The stamp of a sample the stage took.
  void take(std::uint64_t stamp_ns) {
    started_ = true;
    last_ns_ = stamp_ns;
    jumps_ = 0;
  }

  // A new stream (a new clock): any stamp comes first.
  void restart() {
    started_ = false;
    jumps_ = 0;
  }

  bool started() const { return started_; }
  std::uint64_t last_ns() const { return last_ns_; }

 private:
  bool equal_allowed_;
  std::uint64_t max_lead_ns_;
  bool started_ = false;
  std::uint64_t last_ns_ = 0;
  std::uint64_t jump_ns_ = 0;
  int jumps_ = 0;
};

// Why a sample is refused for its stamp, or nullptr: `not_after` words the stage's own rule.
inline const char* stamp_reason(StampOrder::Verdict verdict, const char* not_after) {
  switch (verdict) {
    case StampOrder::Verdict::kInOrder:
      return nullptr;
    case StampOrder::Verdict::kNotAfter:
      return not_after;
    case StampOrder::Verdict::kJumpedAhead:
      return "stamp jumped too far ahead of the one before";
  }
  return not_after;
}

}  // namespace omni::msg

#endif  // OMNI_MSG_STAMP_ORDER_HPP
