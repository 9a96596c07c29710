#ifndef OMNI_RUNTIME_MONOTONIC_CLOCK_HPP
#define OMNI_RUNTIME_MONOTONIC_CLOCK_HPP

#include <cstdint>

namespace omni::runtime {

// CLOCK_MONOTONIC in ns: the time base of real-time runs (DESIGN.md §2).
std::uint64_t monotonic_ns();

}  // namespace omni::runtime

#endif
