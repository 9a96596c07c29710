#ifndef OMNI_HAL_PX4_PX4_CLOCK_HPP
#define OMNI_HAL_PX4_PX4_CLOCK_HPP

#include <cstdint>
#include <limits>
#include <optional>

#include "px4_msgs/msg/TimesyncStatus.hpp"

namespace omni::hal_px4 {

// A PX4 stamp (us since its boot) in ns, as the graph's stamp rules take it, or nothing when no
// clock could read it (it would overflow).
inline std::optional<std::uint64_t> px4_stamp_ns(std::uint64_t px4_us) {
  if (px4_us > std::numeric_limits<std::uint64_t>::max() / 1000) return std::nullopt;
  return px4_us * 1000;
}

// PX4 stamps in microseconds since its boot (hrt_absolute_time); the graph
// runs on CLOCK_MONOTONIC ns (DESIGN.md §2). Two ways to relate them:
//
//  1. Time sync (preferred). PX4's uXRCE-DDS client runs the XRCE time-sync
//     protocol with the agent and publishes TimesyncStatus, whose
//     estimated_offset is the smoothed (companion clock - PX4 clock) in us.
//     The agent answers with the companion's CLOCK_REALTIME, so
//       graph_ns = (px4_us + estimated_offset) * 1000 - (realtime - monotonic)
//     where (realtime - monotonic) is read on this host each time.
//  2. Arrival (fallback, before the first TimesyncStatus or with
//     UXRCE_DDS_SYNCT = 0): the smallest (arrival - PX4 stamp) seen, i.e. the
//     least-delayed sample defines the offset. That overstates every stamp by
//     the link's minimum latency, well under a millisecond on Ethernet and a
//     few on a serial link; hal_status keeps link_ok but the log says which
//     method is in use.
//  3. Lockstep (against the test emulator only): PX4's clock is the sim clock,
//     so graph_ns = px4_us * 1000 and neither of the above is consulted; the
//     wall clock has no say in a lockstep run.
class Px4Clock {
 public:
  enum class Method : std::uint8_t { kNone, kArrival, kTimesync, kLockstep };

  void use_lockstep() {
    method_ = Method::kLockstep;
    offset_ns_ = 0;
  }

  // PX4 smooths its offset, so consecutive samples move it by microseconds. A step larger than
  // kMaxStepNs (PX4 rebooted, the host's realtime clock was set) is taken only once
  // kConfirmations samples in a row agree on it within kMaxStepNs; one corrupt sample would
  // otherwise move every imu stamp, and the graph would refuse them as going back.
  static constexpr std::int64_t kMaxStepNs = 10'000'000;
  static constexpr int kConfirmations = 3;

  // realtime_minus_monotonic_ns: this host's CLOCK_REALTIME - CLOCK_MONOTONIC now. Returns
  // false for a sample held back as an unconfirmed step.
  bool on_timesync(const px4_msgs::msg::dds_::TimesyncStatus_& ts,
                   std::int64_t realtime_minus_monotonic_ns);
  // Every PX4 sample with its arrival time on the graph clock.
  void on_arrival(std::uint64_t px4_us, std::uint64_t arrival_graph_ns);
  // PX4 rebooted: its clock started again, and no offset learnt before says anything of it. The
  // next sample's arrival maps it until time sync answers again, which is then taken at once.
  void on_px4_restart() {
    method_ = method_ == Method::kLockstep ? method_ : Method::kNone;
    step_votes_ = 0;
  }

  Method method() const { return method_; }
  bool valid() const { return method_ != Method::kNone; }
  // Whether a PX4 stamp maps to the graph clock within milliseconds for as long as the link
  // runs. Not by arrival: that offset is the least delay ever seen, and a PX4 crystal slower
  // than the host's walks the mapped times back from there.
  bool synchronised() const { return method_ == Method::kTimesync || method_ == Method::kLockstep; }
  std::uint64_t to_graph_ns(std::uint64_t px4_us) const;
  std::uint64_t to_px4_us(std::uint64_t graph_ns) const;
  // graph_ns - px4_ns.
  std::int64_t offset_ns() const { return offset_ns_; }

 private:
  Method method_ = Method::kNone;
  std::int64_t offset_ns_ = 0;
  std::int64_t step_ns_ = 0;  // the offset a step would go to
  int step_votes_ = 0;
};

}  // namespace omni::hal_px4

#endif
