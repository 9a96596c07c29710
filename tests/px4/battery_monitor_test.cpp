#include "omni/hal_px4/battery_monitor.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace omni::hal_px4 {
namespace {

constexpr std::uint64_t kS = 1'000'000'000;

px4_msgs::msg::dds_::BatteryStatus_ battery(std::uint64_t timestamp_us, float remaining) {
  px4_msgs::msg::dds_::BatteryStatus_ b{};
  b.timestamp = timestamp_us;
  b.connected = true;
  b.voltage_v = 15.6f;
  b.remaining = remaining;
  b.scale = 1.05f;
  return b;
}

TEST(BatteryMonitor, TakesAGoodSample) {
  BatteryMonitor m;
  EXPECT_FALSE(m.known());
  EXPECT_FALSE(m.on_status(battery(1'000'000, 0.8f), 1 * kS).has_value());
  EXPECT_TRUE(m.known());
  EXPECT_FLOAT_EQ(m.voltage_v(), 15.6f);
  EXPECT_FLOAT_EQ(m.remaining(), 0.8f);
  EXPECT_FLOAT_EQ(m.scale(), 1.05f);
}

// Late, an older sample would report a charge the battery had before: the low-battery failsafe
// would act on the past.
TEST(BatteryMonitor, ASampleOlderThanTheLastIsRefusedAndTheLastKept) {
  BatteryMonitor m;
  ASSERT_FALSE(m.on_status(battery(2'000'000, 0.3f), 1 * kS).has_value());
  const auto bad = m.on_status(battery(1'000'000, 0.9f), 1 * kS + 1);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(*bad, "battery_status timestamp not after the previous one");
  EXPECT_FLOAT_EQ(m.remaining(), 0.3f);
  EXPECT_TRUE(m.on_status(battery(2'000'000, 0.2f), 1 * kS + 2).has_value()) << "the same stamp";
  EXPECT_FALSE(m.on_status(battery(3'000'000, 0.29f), 2 * kS).has_value());
  EXPECT_FLOAT_EQ(m.remaining(), 0.29f);
  // One sample from far ahead (a corrupt stamp) is not taken at its word either.
  const auto jump = m.on_status(battery(3'000'000 + 60'000'000, 0.0f), 2 * kS + 1);
  ASSERT_TRUE(jump.has_value());
  EXPECT_EQ(*jump, "battery_status stamp jumped too far ahead of the one before");
  EXPECT_FLOAT_EQ(m.remaining(), 0.29f);
}

TEST(BatteryMonitor, AnAbsurdVoltageOrTimestampIsRefused) {
  BatteryMonitor m;
  auto b = battery(1'000'000, 0.8f);
  b.voltage_v = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(m.on_status(b, kS).has_value());
  b.voltage_v = 500.f;
  EXPECT_TRUE(m.on_status(b, kS).has_value());
  b = battery(std::numeric_limits<std::uint64_t>::max(), 0.8f);
  EXPECT_TRUE(m.on_status(b, kS).has_value());
  EXPECT_FALSE(m.known());
}

// A silent monitor leaves the battery unknown, and PX4 back from a restart (its clock from zero)
// is heard again.
TEST(BatteryMonitor, AfterASilenceTheBatteryIsUnknownAndAnyStampStartsOver) {
  BatteryMonitor m;
  ASSERT_FALSE(m.on_status(battery(900'000'000, 0.5f), 1 * kS).has_value());
  EXPECT_FALSE(m.fell_silent(1 * kS + BatteryMonitor::kSilenceNs));
  EXPECT_TRUE(m.fell_silent(1 * kS + BatteryMonitor::kSilenceNs + 1));
  EXPECT_FALSE(m.fell_silent(1 * kS + BatteryMonitor::kSilenceNs + 2)) << "said once";
  EXPECT_FALSE(m.known());
  EXPECT_EQ(m.remaining(), -1.0);
  EXPECT_EQ(m.voltage_v(), 0.0);
  EXPECT_EQ(m.scale(), 1.0);
  EXPECT_FALSE(m.on_status(battery(2'000'000, 0.5f), 10 * kS).has_value());
  EXPECT_TRUE(m.known());
}

// A PX4 reboot seen on another stream starts the order again at once, without waiting for the
// silence; the charge heard before stands until the new boot's first sample.
TEST(BatteryMonitor, APx4RestartStartsTheOrderAgain) {
  BatteryMonitor m;
  ASSERT_FALSE(m.on_status(battery(600'000'000, 0.5f), 1 * kS).has_value());
  m.on_px4_restart();
  EXPECT_TRUE(m.known());
  EXPECT_FLOAT_EQ(m.remaining(), 0.5f);
  EXPECT_FALSE(m.on_status(battery(5'000'000, 0.45f), 3 * kS).has_value());
  EXPECT_FLOAT_EQ(m.remaining(), 0.45f);
  EXPECT_TRUE(m.on_status(battery(4'000'000, 0.4f), 3 * kS + 1).has_value()) << "ordered again";
}

TEST(BatteryMonitor, ADisconnectedBatteryIsIgnoredNotRefused) {
  BatteryMonitor m;
  auto b = battery(1'000'000, 0.8f);
  b.connected = false;
  b.voltage_v = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(m.on_status(b, kS).has_value());
  EXPECT_FALSE(m.known());
}

}  // namespace
}  // namespace omni::hal_px4
