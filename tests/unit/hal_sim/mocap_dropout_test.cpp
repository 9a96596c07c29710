#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "mocap_test_support.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"
#include "sample_stats.hpp"

namespace omni::hal_sim {
namespace {

constexpr double kFrameStep_s = 1.0 / 120.0;

// Lengths of the runs of seqs missing between delivered frames.
std::vector<std::uint64_t> missing_runs(const std::vector<test::Delivery>& deliveries) {
  std::vector<std::uint64_t> runs;
  std::uint64_t expected = 1;
  for (const auto& d : deliveries) {
    if (d.frame.seq > expected) runs.push_back(d.frame.seq - expected);
    expected = d.frame.seq + 1;
  }
  return runs;
}

TEST(MocapDropout, SingleFrameDropoutsLoseTheConfiguredFraction) {
  MocapConfig config;
  config.dropout_probability = 0.1;
  config.seed = 21;
  MocapModel mocap(config);
  const auto deliveries = test::run_mocap(mocap, 500.0, kFrameStep_s);
  const std::size_t exposed = mocap.frames_exposed();
  ASSERT_EQ(exposed, 60'000u);
  const double lost = static_cast<double>(exposed - deliveries.size()) / exposed;
  std::printf("lost %.4f of %zu frames (expect %.4f)\n", lost, exposed, config.dropout_probability);
  EXPECT_EQ(mocap.frames_lost(), exposed - deliveries.size());
  EXPECT_NEAR(lost, config.dropout_probability,
              test::fraction_tolerance(config.dropout_probability, exposed));
}

TEST(MocapDropout, RandomGapsHaveTheirLengthsAndTheLostFractionTheFormulaGives) {
  MocapConfig config;
  config.dropout_probability = 0.05;
  config.dropout_gap_min_frames = 3;
  config.dropout_gap_max_frames = 7;
  config.seed = 22;
  MocapModel mocap(config);
  const auto deliveries = test::run_mocap(mocap, 1000.0, kFrameStep_s);
  const std::size_t exposed = mocap.frames_exposed();
  ASSERT_EQ(exposed, 120'000u);

  const double p = config.dropout_probability;
  const double mean_gap = 5.0;
  const double expected = p * mean_gap / (1.0 - p + p * mean_gap);
  const double lost = static_cast<double>(exposed - deliveries.size()) / exposed;
  // Frames are correlated within a gap, so the binomial error does not apply. Per renewal
  // cycle (one good frame, or one gap) the delta method gives a standard error of 0.0025 here;
  // 0.015 is six of them.
  std::printf("lost %.4f of %zu frames (expect %.4f)\n", lost, exposed, expected);
  EXPECT_NEAR(lost, expected, 0.015);

  // A gap can start on the frame right after another ends, so a run of missing frames is one
  // gap or several back to back: never shorter than the minimum.
  std::map<std::uint64_t, std::size_t> histogram;
  for (std::uint64_t run : missing_runs(deliveries)) {
    ASSERT_GE(run, config.dropout_gap_min_frames);
    ++histogram[run];
  }
  for (std::uint64_t length = 3; length <= 7; ++length) {
    EXPECT_GT(histogram[length], 100u) << "gaps of " << length << " frames";
  }
}

TEST(MocapDropout, ScheduledWindowsDeliverNothingInside) {
  MocapConfig config;
  config.scheduled_dropouts = {{2.0, 3.0}, {5.0, 5.25}};
  MocapModel mocap(config);
  const auto deliveries = test::run_mocap(mocap, 8.0, 0.001);
  EXPECT_EQ(mocap.frames_exposed(), 960u);
  EXPECT_EQ(mocap.frames_lost(), 120u + 30u);
  EXPECT_EQ(deliveries.size(), 960u - 150u);
  bool seen_before = false;
  bool seen_after = false;
  for (const auto& d : deliveries) {
    const double t = d.frame.stamp_s;
    ASSERT_FALSE(t >= 2.0 && t < 3.0) << t;
    ASSERT_FALSE(t >= 5.0 && t < 5.25) << t;
    seen_before |= t > 2.0 - 0.01 && t < 2.0;
    seen_after |= t >= 3.0 && t < 3.01;
  }
  EXPECT_TRUE(seen_before && seen_after) << "the window edges are exact";
  const auto runs = missing_runs(deliveries);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0], 120u);
  EXPECT_EQ(runs[1], 30u);
}

TEST(MocapDropout, DeliveredInvalidModeFlagsLostFramesAndHoldsTheLastPose) {
  MocapConfig config;
  config.scheduled_dropouts = {{2.0, 3.0}};
  config.dropout_probability = 0.05;
  config.dropout_mode = MocapDropoutMode::kDeliveredInvalid;
  config.seed = 23;
  MocapModel mocap(config);
  const auto deliveries = test::run_mocap(mocap, 8.0, 0.001);
  ASSERT_EQ(deliveries.size(), 960u) << "every frame is delivered";
  std::size_t invalid = 0;
  const MocapFrame* last_valid = nullptr;
  for (std::size_t i = 0; i < deliveries.size(); ++i) {
    const MocapFrame& frame = deliveries[i].frame;
    if (i > 0) {
      ASSERT_EQ(frame.seq, deliveries[i - 1].frame.seq + 1);
    }
    const bool in_window = frame.stamp_s >= 2.0 && frame.stamp_s < 3.0;
    if (in_window) {
      ASSERT_FALSE(frame.tracking_valid) << frame.stamp_s;
    }
    if (frame.tracking_valid) {
      last_valid = &frame;
      continue;
    }
    ++invalid;
    EXPECT_EQ(frame.mean_error_m, 0.0);
    if (last_valid != nullptr) {
      EXPECT_EQ(frame.position_ned_m, last_valid->position_ned_m);
      EXPECT_EQ(frame.attitude.coeffs(), last_valid->attitude.coeffs());
    }
  }
  EXPECT_EQ(invalid, mocap.frames_lost());
  EXPECT_GT(invalid, 120u);
  std::printf("%zu of %zu frames delivered invalid\n", invalid, deliveries.size());
}

}  // namespace
}  // namespace omni::hal_sim
