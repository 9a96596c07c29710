#include "omni/hal_px4/px4_clock.hpp"

namespace omni::hal_px4 {

void Px4Clock::on_timesync(const px4_msgs::msg::dds_::TimesyncStatus_& ts,
                           std::int64_t realtime_minus_monotonic_ns) {
  if (method_ == Method::kLockstep) return;
  // PX4's MAVLink time sync (MAVROS or MAVSDK beside the graph) publishes the same uORB topic: it
  // says nothing of the uXRCE-DDS client's stamps, and taken, it would read PX4's boot-time stamps
  // as this host's realtime clock, every imu stamped 0.
  if (ts.source_protocol != px4_msgs::msg::TimesyncStatus_Constants::SOURCE_PROTOCOL_DDS) return;
  // PX4 publishes zero offsets until its first round trip completes. It synchronises before it
  // creates its writers, so its stamps are on the agent's clock from the first.
  if (ts.estimated_offset == 0 && ts.round_trip_time == 0) return;
  offset_ns_ = -realtime_minus_monotonic_ns;
  method_ = Method::kTimesync;
}

void Px4Clock::on_arrival(std::uint64_t px4_us, std::uint64_t arrival_graph_ns) {
  if (method_ == Method::kTimesync || method_ == Method::kLockstep) return;
  const std::int64_t observed =
      static_cast<std::int64_t>(arrival_graph_ns) - static_cast<std::int64_t>(px4_us * 1000);
  if (method_ == Method::kNone || observed < offset_ns_) offset_ns_ = observed;
  method_ = Method::kArrival;
}

std::uint64_t Px4Clock::to_graph_ns(std::uint64_t px4_us) const {
  const std::int64_t t = static_cast<std::int64_t>(px4_us * 1000) + offset_ns_;
  return t > 0 ? static_cast<std::uint64_t>(t) : 0;
}

std::uint64_t Px4Clock::to_px4_us(std::uint64_t graph_ns) const {
  const std::int64_t t = static_cast<std::int64_t>(graph_ns) - offset_ns_;
  return t > 0 ? static_cast<std::uint64_t>(t / 1000) : 0;
}

}  // namespace omni::hal_px4
