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

// PX4 counts microseconds since its boot (hrt_absolute_time); the graph runs on CLOCK_MONOTONIC
// ns (DESIGN.md §2). What a PX4 stamp on the wire means depends on UXRCE_DDS_SYNCT:
//
//  1. Time sync (SYNCT = 1, PX4's default). PX4's uXRCE-DDS client runs the XRCE time-sync
//     protocol with the agent, and its serialisation adds the estimate of (agent - PX4) to every
//     timestamp it sends and takes it off every one it receives (the session's time_offset is
//     -Timesync::offset()). So the stamps on the wire are already the agent's clock, this
//     host's CLOCK_REALTIME in microseconds, both ways:
//       graph_ns = wire_us * 1000 - (realtime - monotonic)
//     with (realtime - monotonic) read on this host each time. TimesyncStatus says the sync
//     runs; its estimated_offset is PX4 - agent, which PX4 has applied already.
//  2. Arrival (SYNCT = 0, or before the first TimesyncStatus): the smallest (arrival - stamp)
//     seen, i.e. the least-delayed sample defines the offset. That overstates every stamp by
//     the link's minimum latency, well under a millisecond on Ethernet and a few on a serial
//     link; hal_status keeps link_ok but the log says which method is in use.
//  3. Lockstep (against the test emulator only): PX4's clock is the sim clock, so graph_ns =
//     px4_us * 1000 and neither of the above is consulted; the wall clock has no say in a
//     lockstep run.
class Px4Clock {
 public:
  enum class Method : std::uint8_t { kNone, kArrival, kTimesync, kLockstep };

  void use_lockstep() {
    method_ = Method::kLockstep;
    offset_ns_ = 0;
  }

  // realtime_minus_monotonic_ns: this host's CLOCK_REALTIME - CLOCK_MONOTONIC now.
  void on_timesync(const px4_msgs::msg::dds_::TimesyncStatus_& ts,
                   std::int64_t realtime_minus_monotonic_ns);
  // Every PX4 sample with its arrival time on the graph clock.
  void on_arrival(std::uint64_t px4_us, std::uint64_t arrival_graph_ns);
  // PX4 rebooted: its clock started again, and no offset learnt before says anything of it. The
  // next sample's arrival maps it until time sync answers again, which is then taken at once.
  void on_px4_restart() { method_ = method_ == Method::kLockstep ? method_ : Method::kNone; }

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
};

}  // namespace omni::hal_px4

#endif
