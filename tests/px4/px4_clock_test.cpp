// How PX4's clock is related to the graph's: time sync and its guard against one bad sample.
#include <gtest/gtest.h>

#include "omni/hal_px4/px4_clock.hpp"

namespace omni::hal_px4 {
namespace {

px4_msgs::msg::dds_::TimesyncStatus_ sync(std::int64_t offset_us) {
  px4_msgs::msg::dds_::TimesyncStatus_ t{};
  t.estimated_offset = offset_us;
  t.round_trip_time = 400;
  t.source_protocol = px4_msgs::msg::TimesyncStatus_Constants::SOURCE_PROTOCOL_DDS;
  return t;
}

constexpr std::int64_t kRealtimeMinusMonotonicNs = 1'700'000'000'000'000'000;

// With time sync PX4's client sends every stamp already on the agent's clock, this host's
// CLOCK_REALTIME (its serialisation adds the sync's offset), and takes the offset off every stamp
// it receives: a stamp maps through this host's realtime - monotonic, both ways.
TEST(Px4Clock, TimesyncGivesTheGraphTimeOfAPx4Stamp) {
  Px4Clock c;
  // PX4 booted 600 s ago by its clock: its offset, PX4 - agent, is about -1.7e15 us.
  c.on_timesync(sync(600'000'000 - kRealtimeMinusMonotonicNs / 1000), kRealtimeMinusMonotonicNs);
  EXPECT_EQ(c.method(), Px4Clock::Method::kTimesync);
  const std::uint64_t wire_us = kRealtimeMinusMonotonicNs / 1000 + 6'000'000;  // graph 6 s
  EXPECT_EQ(c.to_graph_ns(wire_us), 6'000'000'000u);
  EXPECT_EQ(c.to_px4_us(6'000'000'000), wire_us);
}

// A MAVLink link's time sync on the same topic is not the DDS client's: the clock stays on
// arrival times, as with UXRCE_DDS_SYNCT=0.
TEST(Px4Clock, AMavlinkTimesyncIsNotTheBridgesClock) {
  Px4Clock c;
  for (const std::uint8_t protocol :
       {px4_msgs::msg::TimesyncStatus_Constants::SOURCE_PROTOCOL_MAVLINK,
        px4_msgs::msg::TimesyncStatus_Constants::SOURCE_PROTOCOL_UNKNOWN}) {
    auto t = sync(600'000'000 - kRealtimeMinusMonotonicNs / 1000);
    t.source_protocol = protocol;
    c.on_timesync(t, kRealtimeMinusMonotonicNs);
    EXPECT_EQ(c.method(), Px4Clock::Method::kNone);
  }
  c.on_arrival(600'000'000, 5'000'000'000);
  EXPECT_EQ(c.method(), Px4Clock::Method::kArrival);
  EXPECT_EQ(c.to_graph_ns(600'000'000), 5'000'000'000u);
}

// The offset PX4 reports is what it has already applied: taking it again (as this HAL once did)
// put every stamp decades off, clamped to 0, and every imu and ack was refused. However it moves
// (smoothed, or a PX4 reboot), the mapping follows this host's clocks alone.
TEST(Px4Clock, TheOffsetPx4ReportsIsNotAppliedAgain) {
  Px4Clock c;
  const std::uint64_t wire_us = kRealtimeMinusMonotonicNs / 1000 + 6'000'000;
  for (const std::int64_t offset_us :
       {-kRealtimeMinusMonotonicNs / 1000, std::int64_t{5'000'000}, std::int64_t{-3}}) {
    c.on_timesync(sync(offset_us), kRealtimeMinusMonotonicNs);
    EXPECT_EQ(c.to_graph_ns(wire_us), 6'000'000'000u) << offset_us;
  }
  // The host's realtime clock set forward by a second: the agent's stamps move with it.
  c.on_timesync(sync(-3), kRealtimeMinusMonotonicNs + 1'000'000'000);
  EXPECT_EQ(c.to_graph_ns(wire_us + 1'000'000), 6'000'000'000u);
}

TEST(Px4Clock, LockstepIgnoresTimesync) {
  Px4Clock c;
  c.use_lockstep();
  c.on_timesync(sync(123'456'789), kRealtimeMinusMonotonicNs);
  EXPECT_EQ(c.offset_ns(), 0);
  EXPECT_EQ(c.to_graph_ns(42), 42'000u);
}

// PX4 rebooted (the HAL saw its stamps go back after a silence, which only its own boot time,
// without time sync, does): the offset learnt before says nothing of the new clock. The next
// arrival maps it at once, and time sync, once PX4 runs it, maps on the host's clocks again.
TEST(Px4Clock, AfterAPx4RestartTheClockIsLearntAgainAtOnce) {
  Px4Clock c;
  c.on_timesync(sync(-kRealtimeMinusMonotonicNs / 1000), kRealtimeMinusMonotonicNs);
  c.on_px4_restart();
  EXPECT_FALSE(c.valid());
  c.on_arrival(5'000'000, 700'000'000'000);  // 5 s after its boot, at 700 s on the graph clock
  EXPECT_EQ(c.method(), Px4Clock::Method::kArrival);
  EXPECT_EQ(c.to_graph_ns(5'000'000), 700'000'000'000u);
  c.on_timesync(sync(-kRealtimeMinusMonotonicNs / 1000), kRealtimeMinusMonotonicNs);
  EXPECT_EQ(c.method(), Px4Clock::Method::kTimesync);
  EXPECT_EQ(c.offset_ns(), -kRealtimeMinusMonotonicNs);
}

TEST(Px4Clock, ALockstepClockIsNotRestarted) {
  Px4Clock c;
  c.use_lockstep();
  c.on_px4_restart();
  EXPECT_EQ(c.method(), Px4Clock::Method::kLockstep);
}

}  // namespace
}  // namespace omni::hal_px4
