// How PX4's clock is related to the graph's: time sync and its guard against one bad sample.
#include <gtest/gtest.h>

#include "omni/hal_px4/px4_clock.hpp"

#include <algorithm>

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

// By arrival, 200 Hz samples whose delay on the link is `delay_ns`, PX4 booted at `boot_ns` on
// the graph clock, from graph time `from_ns` for `for_ns`.
void arrive(Px4Clock& c, std::uint64_t boot_ns, std::uint64_t from_ns, std::uint64_t for_ns,
            std::uint64_t delay_ns = 300'000) {
  for (std::uint64_t t = from_ns; t < from_ns + for_ns; t += 5'000'000) {
    c.on_arrival((t - boot_ns) / 1000, t + delay_ns);
  }
}

// PX4 rebooted within its first seconds (its new stamps larger than its old ones, so they never
// went back): every sample now comes "later" than the least delay seen before. Kept, that offset
// would put every imu stamp seconds in the past; the next whole window relearns it.
TEST(Px4Clock, ByArrivalAClockThatFellBehindIsLearntAgain) {
  Px4Clock c;
  arrive(c, 100'000'000'000, 101'000'000'000, 2'000'000'000);  // up 1 s, for 2 s
  const std::uint64_t stamp_us = 1'500'000;
  EXPECT_EQ(c.to_graph_ns(stamp_us), 101'500'300'000u);
  // Down at 103 s, booted again at 104 s, heard from 108 s (up 4 s, past the old 3 s).
  arrive(c, 104'000'000'000, 108'000'000'000, 2'100'000'000);
  EXPECT_EQ(c.method(), Px4Clock::Method::kArrival);
  EXPECT_EQ(c.to_graph_ns(5'000'000), 109'000'300'000u) << "still on the clock before the reboot";
}

// A link that buffered for a while delivers a burst of late samples after its silence: not PX4's
// clock falling behind, and the fresh samples after the burst keep the offset.
TEST(Px4Clock, ByArrivalABurstOfLateSamplesMovesNothing) {
  Px4Clock c;
  arrive(c, 100'000'000'000, 101'000'000'000, 2'000'000'000);
  const std::int64_t offset = c.offset_ns();
  // Silent 103–105 s, then the last 0.5 s of PX4's samples come at once, 1.5–2 s late.
  for (std::uint64_t t = 104'500'000'000; t < 105'000'000'000; t += 5'000'000) {
    c.on_arrival((t - 100'000'000'000) / 1000, 105'000'000'000 + (t - 104'500'000'000) / 100);
  }
  arrive(c, 100'000'000'000, 105'010'000'000, 3'000'000'000);
  EXPECT_EQ(c.offset_ns(), offset);
}

// A PX4 crystal 100 ppm slower than the host's: by arrival the mapped stamps fall behind by
// 0.1 ms a second, and are caught up once that reaches kArrivalRelearnNs.
TEST(Px4Clock, ByArrivalASlowCrystalIsFollowed) {
  Px4Clock c;
  const std::uint64_t boot_ns = 100'000'000'000;
  std::uint64_t worst_lag_ns = 0;
  for (std::uint64_t t = boot_ns + 1'000'000'000; t < boot_ns + 1'000'000'000'000; t += 5'000'000) {
    const std::uint64_t px4_us = (t - boot_ns) / 1000 * 9999 / 10000;  // 100 ppm slow
    c.on_arrival(px4_us, t + 300'000);
    worst_lag_ns = std::max(worst_lag_ns, t + 300'000 - c.to_graph_ns(px4_us));
  }
  EXPECT_LE(worst_lag_ns, static_cast<std::uint64_t>(Px4Clock::kArrivalRelearnNs) + 1'000'000)
      << "without relearning the lag reaches 100 ms after 1000 s";
}

TEST(Px4Clock, ALockstepClockIsNotRestarted) {
  Px4Clock c;
  c.use_lockstep();
  c.on_px4_restart();
  EXPECT_EQ(c.method(), Px4Clock::Method::kLockstep);
}

}  // namespace
}  // namespace omni::hal_px4
