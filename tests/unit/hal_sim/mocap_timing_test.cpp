#include <algorithm>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "mocap_test_support.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"

namespace omni::hal_sim {
namespace {

TEST(MocapTiming, DefaultsAreTheDesignTable) {
  const MocapConfig config;
  EXPECT_EQ(config.rate_hz, 120.0);
  EXPECT_EQ(config.latency_s, 0.0055);
  EXPECT_EQ(config.position_sigma_m, 0.0005);
  EXPECT_NEAR(config.attitude_sigma_rad, 0.1 * std::numbers::pi / 180.0, 1e-18);
  EXPECT_EQ(config.dropout_probability, 0.0);
  EXPECT_EQ(config.outlier_probability, 0.0);
  EXPECT_EQ(validate(config), "");
}

TEST(MocapTiming, DeliversTheConfiguredRateOnMillisecondSteps) {
  MocapModel mocap(MocapConfig{});
  const auto deliveries = test::run_mocap(mocap, 10.0, 0.001);
  std::printf("frames in 10 s: %zu\n", deliveries.size());
  ASSERT_EQ(deliveries.size(), 1200u);
  EXPECT_EQ(mocap.frames_exposed(), 1200u);
  for (std::size_t i = 1; i < deliveries.size(); ++i) {
    const MocapFrame& previous = deliveries[i - 1].frame;
    const MocapFrame& frame = deliveries[i].frame;
    ASSERT_EQ(frame.seq, previous.seq + 1);
    const double gap_s = frame.stamp_s - previous.stamp_s;
    // On 1 ms steps, 120 Hz frames land 8 or 9 ms apart.
    EXPECT_TRUE(std::abs(gap_s - 0.008) < 1e-9 || std::abs(gap_s - 0.009) < 1e-9) << gap_s;
  }
  const double mean_period_s =
      (deliveries.back().frame.stamp_s - deliveries.front().frame.stamp_s) /
      static_cast<double>(deliveries.size() - 1);
  EXPECT_NEAR(mean_period_s, 1.0 / 120.0, 1e-5);
  EXPECT_EQ(deliveries.front().frame.seq, 1u);
}

TEST(MocapTiming, EachFrameArrivesLatencyAfterItsStampAndInOrder) {
  MocapModel mocap(MocapConfig{});
  const double step_s = 0.001;
  const auto deliveries = test::run_mocap(mocap, 5.0, step_s);
  ASSERT_EQ(deliveries.size(), 600u);
  double worst_wait_s = 0.0;
  for (std::size_t i = 0; i < deliveries.size(); ++i) {
    const test::Delivery& d = deliveries[i];
    ASSERT_NEAR(d.frame.delivery_s - d.frame.stamp_s, 0.0055, 1e-12);
    // Popped at the first step at or after its delivery time, never before.
    ASSERT_GE(d.popped_at_s, d.frame.delivery_s - 1e-9);
    ASSERT_LT(d.popped_at_s, d.frame.delivery_s + step_s);
    worst_wait_s = std::max(worst_wait_s, d.popped_at_s - d.frame.stamp_s);
    if (i > 0) {
      ASSERT_GT(d.frame.stamp_s, deliveries[i - 1].frame.stamp_s);
    }
  }
  std::printf("stamp to pop at most %.4f s on %.3f s steps\n", worst_wait_s, step_s);
}

TEST(MocapTiming, ZeroLatencyIsPoppableAtOnceAndLongLatencyQueuesWithoutLoss) {
  MocapConfig zero;
  zero.latency_s = 0.0;
  MocapModel immediate(zero);
  immediate.sample(test::moving_truth(0.0));
  MocapFrame frame;
  ASSERT_TRUE(immediate.pop_ready(0.0, frame));
  EXPECT_EQ(frame.stamp_s, 0.0);
  EXPECT_FALSE(immediate.pop_ready(0.0, frame));

  MocapConfig slow;
  slow.latency_s = 0.2;  // 24 frames in flight at 120 Hz
  MocapModel delayed(slow);
  const auto deliveries = test::run_mocap(delayed, 3.0, 0.001);
  EXPECT_EQ(deliveries.size(), 360u);
  EXPECT_EQ(delayed.frames_evicted(), 0u);
  for (std::size_t i = 1; i < deliveries.size(); ++i) {
    ASSERT_EQ(deliveries[i].frame.seq, deliveries[i - 1].frame.seq + 1);
    // Frames still in flight when the run stopped were drained later; the rest came on time.
    if (deliveries[i].frame.delivery_s < 3.0) {
      ASSERT_LT(deliveries[i].popped_at_s - deliveries[i].frame.delivery_s, 0.001);
    }
  }
}

TEST(MocapTiming, ACallerThatNeverPopsLosesTheOldestFramesNotMemory) {
  MocapConfig config;
  config.latency_s = 0.0;
  MocapModel mocap(config);
  for (int k = 0; k < 1200; ++k) mocap.sample(test::moving_truth(k / 120.0));
  EXPECT_EQ(mocap.frames_evicted(), 1200u - kMocapMaxFramesInFlight);
  MocapFrame frame;
  ASSERT_TRUE(mocap.pop_ready(100.0, frame));
  EXPECT_EQ(frame.seq, 1200u - kMocapMaxFramesInFlight + 1);
}

}  // namespace
}  // namespace omni::hal_sim
