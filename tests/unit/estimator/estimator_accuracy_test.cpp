// The estimator against ground truth on simulated flight data (hal-sim's IMU and mocap models,
// DESIGN.md §6 default noise): accuracy, consistency, latency compensation, outlier gating and
// dropouts, as issue 4 specifies them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sim_flight.hpp"

namespace omni {
namespace {

using test::FlightConfig;
using test::FlightLog;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSettleS = 5.0;  // initial velocity and bias convergence, excluded from RMS

void report(const char* what, const test::ErrorRms& r) {
  std::printf("  %s: position %.3f mm, velocity %.2f mm/s, attitude %.4f deg RMS\n", what,
              r.position_m * 1e3, r.velocity_m_s * 1e3, r.attitude_rad / kDeg);
}

FlightLog fly_with(const FlightConfig& cfg) {
  estimator::EstimatorPipeline pipeline;
  return test::fly(cfg, pipeline);
}

TEST(EstimatorAccuracy, SixtySecondsOfFlightMeetTheRmsBounds) {
  const FlightConfig cfg;
  const FlightLog log = fly_with(cfg);
  ASSERT_GT(log.samples.size(), 59000u);
  const test::ErrorRms rms = test::rms_after(log, kSettleS);
  report("60 s flight", rms);
  EXPECT_LE(rms.position_m, 0.003);
  EXPECT_LE(rms.velocity_m_s, 0.02);
  EXPECT_LE(rms.attitude_rad, 0.3 * kDeg);
  for (const auto& s : log.samples) {
    if (s.t_s < 0.1) continue;
    ASSERT_EQ(s.estimate.status, msg::ESTIMATE_OK) << "at t = " << s.t_s;
  }
  // The biases are learnt, not just absorbed: within a third of their true size by the end.
  const auto& last = log.samples.back();
  const Eigen::Vector3d bg(last.estimate.gyro_bias_frd_rad_s[0],
                           last.estimate.gyro_bias_frd_rad_s[1],
                           last.estimate.gyro_bias_frd_rad_s[2]);
  const Eigen::Vector3d ba(last.estimate.accel_bias_frd_m_s2[0],
                           last.estimate.accel_bias_frd_m_s2[1],
                           last.estimate.accel_bias_frd_m_s2[2]);
  EXPECT_LT((bg - last.gyro_bias).norm(), last.gyro_bias.norm() / 3.0) << bg.transpose();
  EXPECT_LT((ba - last.accel_bias).norm(), last.accel_bias.norm() / 3.0) << ba.transpose();
  EXPECT_EQ(last.estimate.reset_count, 1u);
}

TEST(EstimatorAccuracy, NeesStaysWithinTheChiSquareBoundsOnAverage) {
  // Five seeds, 20 s each: the averaged NEES of [δp, δv, δθ] (9 dof) over runs and time must
  // lie in the two-sided 95% interval of χ²(9 · runs) / runs, taken per sample time and
  // averaged, and each run's mean must lie in χ²(9)'s per-sample 95% interval.
  constexpr int kRuns = 5;
  constexpr double kLo9 = 2.700, kHi9 = 19.023;                 // χ²(9): 2.5% and 97.5%
  constexpr double kLo45 = 28.366 / 5.0, kHi45 = 65.410 / 5.0;  // χ²(45)/5
  double grand = 0.0;
  std::size_t grand_n = 0;
  std::size_t inside_avg = 0, avg_n = 0;
  std::vector<std::vector<double>> runs;
  for (int r = 0; r < kRuns; ++r) {
    FlightConfig cfg;
    cfg.duration_s = 20.0;
    cfg.imu.seed = 100 + r;
    cfg.mocap.seed = 200 + r;
    const FlightLog log = fly_with(cfg);
    double sum = 0.0;
    std::size_t n = 0;
    std::vector<double> after;
    for (std::size_t i = 0; i < log.samples.size(); ++i) {
      if (log.samples[i].t_s < kSettleS) continue;
      ASSERT_GE(log.nees[i], 0.0);
      sum += log.nees[i];
      after.push_back(log.nees[i]);
      ++n;
    }
    const double mean = sum / static_cast<double>(n);
    EXPECT_GT(mean, kLo9) << "run " << r;
    EXPECT_LT(mean, kHi9) << "run " << r;
    grand += sum;
    grand_n += n;
    runs.push_back(std::move(after));
  }
  const std::size_t len = std::min_element(runs.begin(), runs.end(), [](auto& a, auto& b) {
                            return a.size() < b.size();
                          })->size();
  for (std::size_t i = 0; i < len; ++i) {
    double avg = 0.0;
    for (const auto& run : runs) avg += run[i] / kRuns;
    inside_avg += (avg > kLo45 && avg < kHi45) ? 1 : 0;
    ++avg_n;
  }
  const double grand_mean = grand / static_cast<double>(grand_n);
  std::printf("  NEES(9) mean over %d runs: %.2f; share of averaged samples inside: %.3f\n", kRuns,
              grand_mean, static_cast<double>(inside_avg) / static_cast<double>(avg_n));
  EXPECT_GT(grand_mean, kLo45);
  EXPECT_LT(grand_mean, kHi45);
  // Samples are correlated in time, so the share inside is looser than 95%, but a filter
  // that is over- or under-confident by 2x falls far below it.
  EXPECT_GT(static_cast<double>(inside_avg) / static_cast<double>(avg_n), 0.80)
      << "grand mean " << grand_mean;
}

TEST(EstimatorAccuracy, TenMillisecondsOfMocapLatencyCostsLessThanHalfAgain) {
  FlightConfig zero;
  zero.duration_s = 30.0;
  zero.mocap.latency_s = 0.0;
  FlightConfig late = zero;
  late.mocap.latency_s = 0.010;
  const test::ErrorRms r0 = test::rms_after(fly_with(zero), kSettleS);
  const test::ErrorRms r10 = test::rms_after(fly_with(late), kSettleS);
  report("latency 0 ms", r0);
  report("latency 10 ms", r10);
  EXPECT_LE(r10.position_m, 1.5 * r0.position_m) << r0.position_m;
  EXPECT_LE(r10.velocity_m_s, 1.5 * r0.velocity_m_s) << r0.velocity_m_s;
  EXPECT_LE(r10.attitude_rad, 1.5 * r0.attitude_rad) << r0.attitude_rad;
  EXPECT_LE(r10.position_m, 0.003);
}

TEST(EstimatorAccuracy, OnePercentOfHalfMetreJumpsAreAllRejected) {
  FlightConfig cfg;
  cfg.mocap.outlier_probability = 0.01;
  cfg.mocap.outlier_position_m = 0.5;
  estimator::EstimatorPipeline pipeline;
  const FlightLog log = test::fly(cfg, pipeline);
  ASSERT_GT(log.outliers_injected, 40u);
  const std::uint64_t gated = pipeline.filter().counters().gated;
  EXPECT_GE(gated, log.outliers_injected);
  // A good pose falls outside the gate with probability ~4e-5: allow a stray one or two.
  EXPECT_LE(gated, log.outliers_injected + 2);
  EXPECT_EQ(log.statuses.back().rejected_count, gated);
  const test::ErrorRms rms = test::rms_after(log, kSettleS);
  report("1% outliers", rms);
  std::printf("  outliers injected %llu, gated %llu\n",
              static_cast<unsigned long long>(log.outliers_injected),
              static_cast<unsigned long long>(gated));
  EXPECT_LE(rms.position_m, 0.003);
  EXPECT_LE(rms.velocity_m_s, 0.02);
  EXPECT_LE(rms.attitude_rad, 0.3 * kDeg);
  double worst = 0.0;
  for (const auto& s : log.samples) {
    if (s.t_s > kSettleS) worst = std::max(worst, test::position_error_m(s));
  }
  EXPECT_LT(worst, 0.01) << "an outlier pulled the estimate";
  EXPECT_EQ(log.samples.back().estimate.reset_count, 1u);
}

TEST(EstimatorDropout, HalfASecondGapDegradesStaysWithinFiveCmAndRecovers) {
  FlightConfig cfg;
  cfg.duration_s = 25.0;
  constexpr double kGap0 = 15.0, kGap1 = 15.5;
  cfg.mocap.scheduled_dropouts = {{kGap0, kGap1}};
  const FlightLog log = fly_with(cfg);
  bool degraded = false;
  double worst_in_gap = 0.0;
  for (const auto& s : log.samples) {
    const double err = test::position_error_m(s);
    if (s.t_s > kGap0 + 0.1 && s.t_s < kGap1) {
      EXPECT_EQ(s.estimate.status, msg::ESTIMATE_DEGRADED) << "at " << s.t_s;
      degraded = degraded || s.estimate.status == msg::ESTIMATE_DEGRADED;
    }
    if (s.t_s >= kGap0 && s.t_s < kGap1 + 0.2) worst_in_gap = std::max(worst_in_gap, err);
    if (s.t_s >= kGap1 + 0.2) {
      ASSERT_EQ(s.estimate.status, msg::ESTIMATE_OK) << "at " << s.t_s;
      ASSERT_LT(err, 0.005) << "not recovered at " << s.t_s;
    }
    EXPECT_NE(s.estimate.status, msg::ESTIMATE_LOST) << "at " << s.t_s;
  }
  std::printf("  worst position error in and just after the 0.5 s gap: %.2f mm\n",
              worst_in_gap * 1e3);
  EXPECT_TRUE(degraded);
  EXPECT_LE(worst_in_gap, 0.05);
  EXPECT_EQ(log.samples.back().estimate.reset_count, 1u);
}

TEST(EstimatorDropout, TwoSecondGapIsLostThenReanchors) {
  FlightConfig cfg;
  cfg.duration_s = 22.0;
  constexpr double kGap0 = 15.0, kGap1 = 17.0;
  cfg.mocap.scheduled_dropouts = {{kGap0, kGap1}};
  const FlightLog log = fly_with(cfg);
  bool lost = false;
  for (const auto& s : log.samples) {
    if (s.t_s > kGap0 + 1.05 && s.t_s < kGap1) {
      EXPECT_EQ(s.estimate.status, msg::ESTIMATE_LOST) << "at " << s.t_s;
      lost = true;
    }
    if (s.t_s > kGap1 + 0.5) {
      ASSERT_EQ(s.estimate.status, msg::ESTIMATE_OK) << "at " << s.t_s;
      ASSERT_LT(test::position_error_m(s), 0.005) << "at " << s.t_s;
    }
  }
  EXPECT_TRUE(lost);
  EXPECT_EQ(log.samples.back().estimate.reset_count, 2u) << "a pose after LOST re-anchors";
}

}  // namespace
}  // namespace omni
