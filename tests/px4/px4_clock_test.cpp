// How PX4's clock is related to the graph's: time sync and its guard against one bad sample.
#include <gtest/gtest.h>

#include "omni/hal_px4/px4_clock.hpp"

namespace omni::hal_px4 {
namespace {

px4_msgs::msg::dds_::TimesyncStatus_ sync(std::int64_t offset_us) {
  px4_msgs::msg::dds_::TimesyncStatus_ t{};
  t.estimated_offset = offset_us;
  t.round_trip_time = 400;
  return t;
}

constexpr std::int64_t kRealtimeMinusMonotonicNs = 1'700'000'000'000'000'000;

TEST(Px4Clock, TimesyncGivesTheGraphTimeOfAPx4Stamp) {
  Px4Clock c;
  ASSERT_TRUE(c.on_timesync(sync(1'700'000'000'000'000 + 5'000'000), kRealtimeMinusMonotonicNs));
  EXPECT_EQ(c.method(), Px4Clock::Method::kTimesync);
  EXPECT_EQ(c.to_graph_ns(1'000'000), 6'000'000'000u);
  EXPECT_EQ(c.to_px4_us(6'000'000'000), 1'000'000u);
}

// PX4 smooths its offset: small moves are taken at once. One sample far off (corrupt) is held
// back and the offset stays; a real step (PX4 rebooted) is taken once three samples agree.
TEST(Px4Clock, AnOffsetStepIsTakenOnlyOnceSamplesAgree) {
  Px4Clock c;
  const std::int64_t base = 1'700'000'000'000'000;
  ASSERT_TRUE(c.on_timesync(sync(base), kRealtimeMinusMonotonicNs));
  const std::int64_t offset = c.offset_ns();
  EXPECT_TRUE(c.on_timesync(sync(base + 3), kRealtimeMinusMonotonicNs));
  EXPECT_EQ(c.offset_ns(), offset + 3'000);

  EXPECT_FALSE(c.on_timesync(sync(base - 20'000'000), kRealtimeMinusMonotonicNs));
  EXPECT_EQ(c.offset_ns(), offset + 3'000) << "one corrupt sample moves nothing";
  EXPECT_TRUE(c.on_timesync(sync(base + 5), kRealtimeMinusMonotonicNs));
  EXPECT_EQ(c.offset_ns(), offset + 5'000);

  const std::int64_t rebooted = base + 60'000'000;  // a minute of PX4 uptime lost
  EXPECT_FALSE(c.on_timesync(sync(rebooted), kRealtimeMinusMonotonicNs));
  EXPECT_FALSE(c.on_timesync(sync(rebooted + 40), kRealtimeMinusMonotonicNs));
  EXPECT_EQ(c.offset_ns(), offset + 5'000);
  EXPECT_TRUE(c.on_timesync(sync(rebooted + 80), kRealtimeMinusMonotonicNs));
  EXPECT_EQ(c.offset_ns(), (rebooted + 80) * 1000 - kRealtimeMinusMonotonicNs);

  // Samples that disagree among themselves never make a step.
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(c.on_timesync(sync(rebooted + (i % 2 == 0 ? 1 : -1) * 30'000'000),
                               kRealtimeMinusMonotonicNs));
  }
  EXPECT_EQ(c.offset_ns(), (rebooted + 80) * 1000 - kRealtimeMinusMonotonicNs);
}

TEST(Px4Clock, LockstepIgnoresTimesync) {
  Px4Clock c;
  c.use_lockstep();
  EXPECT_TRUE(c.on_timesync(sync(123'456'789), kRealtimeMinusMonotonicNs));
  EXPECT_EQ(c.offset_ns(), 0);
  EXPECT_EQ(c.to_graph_ns(42), 42'000u);
}

// PX4 rebooted (the HAL saw its stamps go back after a silence): the offset learnt before says
// nothing of the new clock. The next arrival maps it at once, and time sync's next sample is
// taken as it comes, not held back as a step to confirm.
TEST(Px4Clock, AfterAPx4RestartTheClockIsLearntAgainAtOnce) {
  Px4Clock c;
  const std::int64_t base = 1'700'000'000'000'000;
  ASSERT_TRUE(c.on_timesync(sync(base + 600'000'000), kRealtimeMinusMonotonicNs));
  c.on_px4_restart();
  EXPECT_FALSE(c.valid());
  c.on_arrival(5'000'000, 700'000'000'000);  // 5 s after its boot, at 700 s on the graph clock
  EXPECT_EQ(c.method(), Px4Clock::Method::kArrival);
  EXPECT_EQ(c.to_graph_ns(5'000'000), 700'000'000'000u);
  EXPECT_TRUE(c.on_timesync(sync(base), kRealtimeMinusMonotonicNs)) << "taken, not confirmed";
  EXPECT_EQ(c.method(), Px4Clock::Method::kTimesync);
  EXPECT_EQ(c.offset_ns(), base * 1000 - kRealtimeMinusMonotonicNs);
}

TEST(Px4Clock, ALockstepClockIsNotRestarted) {
  Px4Clock c;
  c.use_lockstep();
  c.on_px4_restart();
  EXPECT_EQ(c.method(), Px4Clock::Method::kLockstep);
}

}  // namespace
}  // namespace omni::hal_px4
