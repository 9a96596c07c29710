#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "mocap_test_support.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"
#include "sample_stats.hpp"

namespace omni::hal_sim {
namespace {

constexpr double kFrameStep_s = 1.0 / 120.0;

TEST(MocapNoise, PositionAndAttitudeSigmaMatchTheConfig) {
  const MocapConfig config;  // 0.5 mm, 0.1 deg
  MocapModel mocap(config);
  const auto deliveries = test::run_mocap(mocap, 500.0, kFrameStep_s);
  const std::size_t n = deliveries.size();
  ASSERT_EQ(n, 60'000u);
  for (int axis = 0; axis < 3; ++axis) {
    test::SampleStats position;
    test::SampleStats attitude;
    for (const auto& d : deliveries) {
      position.add(test::position_error_ned_m(d.frame)[axis]);
      attitude.add(test::attitude_error_frd_rad(d.frame)[axis]);
    }
    std::printf(
        "axis %d: position sigma %.4f mm (expect %.4f), attitude sigma %.5f deg "
        "(expect %.5f)\n",
        axis, position.stddev() * 1e3, config.position_sigma_m * 1e3,
        attitude.stddev() * 180.0 / std::numbers::pi,
        config.attitude_sigma_rad * 180.0 / std::numbers::pi);
    EXPECT_NEAR(position.stddev(), config.position_sigma_m,
                test::stddev_tolerance(config.position_sigma_m, n));
    EXPECT_NEAR(position.mean(), 0.0, test::mean_tolerance(config.position_sigma_m, n));
    EXPECT_NEAR(attitude.stddev(), config.attitude_sigma_rad,
                test::stddev_tolerance(config.attitude_sigma_rad, n));
    EXPECT_NEAR(attitude.mean(), 0.0, test::mean_tolerance(config.attitude_sigma_rad, n));
  }
  for (const auto& d : deliveries) {
    ASSERT_TRUE(d.frame.tracking_valid);
    ASSERT_EQ(d.frame.mean_error_m, config.mean_error_m);
    ASSERT_NEAR(d.frame.attitude.norm(), 1.0, 1e-12);
  }
}

TEST(MocapNoise, NoiselessFramesAreTheTruth) {
  MocapModel mocap(test::noiseless_mocap());
  const auto deliveries = test::run_mocap(mocap, 2.0, 0.001);
  ASSERT_EQ(deliveries.size(), 240u);
  for (const auto& d : deliveries) {
    ASSERT_LT(test::position_error_ned_m(d.frame).norm(), 1e-15);
    ASSERT_LT(test::attitude_error_frd_rad(d.frame).norm(), 1e-12);
  }
}

TEST(MocapNoise, OutliersHitTheConfiguredFractionOfSingleFramesWithTheConfiguredJump) {
  MocapConfig config;
  config.outlier_probability = 0.02;
  config.outlier_position_m = 0.05;
  config.outlier_attitude_rad = 5.0 * std::numbers::pi / 180.0;
  config.seed = 9;
  MocapModel mocap(config);
  const auto deliveries = test::run_mocap(mocap, 500.0, kFrameStep_s);
  const std::size_t n = deliveries.size();
  ASSERT_EQ(n, 60'000u);

  std::size_t outliers = 0;
  std::size_t consecutive = 0;
  bool previous_was_outlier = false;
  test::SampleStats jump_m;
  test::SampleStats turn_rad;
  double worst_ordinary_m = 0.0;
  for (const auto& d : deliveries) {
    const double position_error_m = test::position_error_ned_m(d.frame).norm();
    const double attitude_error_rad = test::attitude_error_frd_rad(d.frame).norm();
    // The jump is a hundred noise sigmas: the truth alone tells outlier frames apart.
    const bool looks_like_outlier = position_error_m > 0.5 * config.outlier_position_m;
    ASSERT_EQ(looks_like_outlier, d.frame.injected_outlier) << "frame " << d.frame.seq;
    ASSERT_TRUE(d.frame.tracking_valid);
    if (d.frame.injected_outlier) {
      ++outliers;
      if (previous_was_outlier) ++consecutive;
      jump_m.add(position_error_m);
      turn_rad.add(attitude_error_rad);
      // The jump plus noise along it: 0.5 mm and 0.1 deg sigmas, allowed 6 of them.
      ASSERT_NEAR(position_error_m, config.outlier_position_m, 6 * config.position_sigma_m);
      ASSERT_NEAR(attitude_error_rad, config.outlier_attitude_rad, 6 * config.attitude_sigma_rad);
    } else {
      worst_ordinary_m = std::max(worst_ordinary_m, position_error_m);
    }
    previous_was_outlier = d.frame.injected_outlier;
  }
  const double fraction = static_cast<double>(outliers) / static_cast<double>(n);
  std::printf(
      "outliers %zu of %zu (%.4f, expect %.4f), mean jump %.5f m, mean turn %.4f deg, "
      "back-to-back %zu, worst ordinary error %.5f m\n",
      outliers, n, fraction, config.outlier_probability, jump_m.mean(),
      turn_rad.mean() * 180.0 / std::numbers::pi, consecutive, worst_ordinary_m);
  EXPECT_NEAR(fraction, config.outlier_probability,
              test::fraction_tolerance(config.outlier_probability, n));
  // Independent per frame: back-to-back outliers are as rare as p^2, not the rule.
  EXPECT_LT(static_cast<double>(consecutive),
            n * config.outlier_probability * config.outlier_probability * 2 + 10);
  EXPECT_NEAR(jump_m.mean(), config.outlier_position_m,
              test::mean_tolerance(config.position_sigma_m * 2, outliers));
}

}  // namespace
}  // namespace omni::hal_sim
