#ifndef OMNI_BUS_FASTDDS_DURATION_HPP
#define OMNI_BUS_FASTDDS_DURATION_HPP

#include <fastdds/rtps/common/Time_t.h>

#include <chrono>
#include <cstdint>

namespace omni::bus::detail {

// lib/bus's Qos says "none" with a zero duration; Fast DDS says it with an infinite one.
inline eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds ns) {
  if (ns.count() <= 0) return eprosima::fastrtps::c_TimeInfinite;
  return {static_cast<std::int32_t>(ns.count() / 1'000'000'000),
          static_cast<std::uint32_t>(ns.count() % 1'000'000'000)};
}

}  // namespace omni::bus::detail

#endif  // OMNI_BUS_FASTDDS_DURATION_HPP
