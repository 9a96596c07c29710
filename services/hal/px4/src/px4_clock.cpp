#include "omni/hal_px4/px4_clock.hpp"

namespace omni::hal_px4 {

bool Px4Clock::on_timesync(const px4_msgs::msg::dds_::TimesyncStatus_& ts,
                           std::int64_t realtime_minus_monotonic_ns) {
  // PX4 publishes zero offsets until its first round trip completes.
  if (method_ == Method::kLockstep) return true;
  if (ts.estimated_offset == 0 && ts.round_trip_time == 0) return true;
  const std::int64_t offset = ts.estimated_offset * 1000 - realtime_minus_monotonic_ns;
  const auto apart = [](std::int64_t a, std::int64_t b) {
    return a > b ? a - b > kMaxStepNs : b - a > kMaxStepNs;
  };
  if (method_ == Method::kTimesync && apart(offset, offset_ns_)) {
    step_votes_ = step_votes_ > 0 && !apart(offset, step_ns_) ? step_votes_ + 1 : 1;
    step_ns_ = offset;
    if (step_votes_ < kConfirmations) return false;
  }
  step_votes_ = 0;
  offset_ns_ = offset;
  method_ = Method::kTimesync;
  return true;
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
