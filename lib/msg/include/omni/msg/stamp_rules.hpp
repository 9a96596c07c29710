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

}  // namespace omni::msg

#endif  // OMNI_MSG_STAMP_RULES_HPP
