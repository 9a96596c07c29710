#ifndef OMNI_BUS_EVENTS_HPP
#define OMNI_BUS_EVENTS_HPP

#include <cstdint>

namespace omni::bus {

// DDS status events seen by a node since it started.
struct EventCounts {
  std::uint64_t incompatible_qos = 0;
  std::uint64_t deadline_missed = 0;
  std::uint64_t liveliness_changed = 0;
  // Samples that arrived but would not decode (bad bytes from a foreign or broken writer):
  // taken out of the reader and dropped, never handed to the service.
  std::uint64_t undecodable = 0;
};

}  // namespace omni::bus

#endif  // OMNI_BUS_EVENTS_HPP
