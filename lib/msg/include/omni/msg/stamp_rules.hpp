#ifndef OMNI_MSG_STAMP_RULES_HPP
#define OMNI_MSG_STAMP_RULES_HPP

#include <cstdint>

#include "omni/msg/header.hpp"

namespace omni::msg {

// The header of a pipeline stage's output for one input (DESIGN.md §2):
// the value holds when the input's did, origin_ns travels on unchanged so
// the HAL can pair and time the pass, the clock is the input's, and seq is
// the stage's own.
inline StampHeader answering(const StampHeader& input, std::uint64_t seq) {
  return StampHeader{input.stamp_ns, input.origin_ns, seq, input.clock_id};
}

// The same sample said again by its writer: a lockstep HAL repeats its first step until the
// graph has come up to answer it. A repeat is answered again, never rejected as a stamp that
// did not advance.
inline bool same_sample(const StampHeader& a, const StampHeader& b) {
  return a.stamp_ns == b.stamp_ns && a.origin_ns == b.origin_ns && a.seq == b.seq &&
         a.clock_id == b.clock_id;
}

}  // namespace omni::msg

#endif  // OMNI_MSG_STAMP_RULES_HPP
