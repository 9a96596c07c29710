#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "mocap_test_support.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"

namespace omni::hal_sim {
namespace {

bool same_pose(const MocapFrame& a, const MocapFrame& b) {
  return a.position_ned_m == b.position_ned_m && a.attitude.coeffs() == b.attitude.coeffs();
}

bool same(const MocapFrame& a, const MocapFrame& b) {
  return same_pose(a, b) && a.stamp_s == b.stamp_s && a.delivery_s == b.delivery_s &&
         a.seq == b.seq && a.tracking_valid == b.tracking_valid &&
         a.mean_error_m == b.mean_error_m && a.injected_outlier == b.injected_outlier;
}

MocapConfig everything_on(std::uint64_t seed) {
  MocapConfig config;
  config.dropout_probability = 0.05;
  config.dropout_gap_max_frames = 4;
  config.outlier_probability = 0.05;
  config.scheduled_dropouts = {{1.0, 1.5}};
  config.seed = seed;
  return config;
}

TEST(MocapDeterminism, SameSeedReplaysBitForBitAndAnotherSeedDoesNot) {
  MocapModel a(everything_on(31));
  MocapModel b(everything_on(31));
  MocapModel c(everything_on(32));
  const auto da = test::run_mocap(a, 20.0, 0.001);
  const auto db = test::run_mocap(b, 20.0, 0.001);
  const auto dc = test::run_mocap(c, 20.0, 0.001);
  ASSERT_EQ(da.size(), db.size());
  for (std::size_t i = 0; i < da.size(); ++i) {
    ASSERT_TRUE(same(da[i].frame, db[i].frame)) << "frame " << i;
    ASSERT_EQ(da[i].popped_at_s, db[i].popped_at_s);
  }
  // Another seed: other noise on every frame, and other frames lost.
  std::map<std::uint64_t, const MocapFrame*> by_seq;
  for (const auto& d : dc) by_seq[d.frame.seq] = &d.frame;
  std::size_t shared = 0;
  for (const auto& d : da) {
    const auto it = by_seq.find(d.frame.seq);
    if (it == by_seq.end()) continue;
    ++shared;
    ASSERT_FALSE(same_pose(d.frame, *it->second)) << "seq " << d.frame.seq;
  }
  EXPECT_GT(shared, 1000u);
  std::vector<std::uint64_t> seqs_a;
  std::vector<std::uint64_t> seqs_c;
  for (const auto& d : da) seqs_a.push_back(d.frame.seq);
  for (const auto& d : dc) seqs_c.push_back(d.frame.seq);
  EXPECT_NE(seqs_a, seqs_c) << "the same frames were lost under another seed";
}

TEST(MocapDeterminism, SwitchingDropoutsOnLeavesTheSurvivingFramesUnchanged) {
  MocapConfig plain;
  plain.outlier_probability = 0.05;
  plain.seed = 41;
  MocapConfig lossy = plain;
  lossy.dropout_probability = 0.2;
  lossy.dropout_gap_max_frames = 3;
  lossy.scheduled_dropouts = {{3.0, 4.0}};
  MocapModel a(plain);
  MocapModel b(lossy);
  const auto all = test::run_mocap(a, 10.0, 0.001);
  const auto survivors = test::run_mocap(b, 10.0, 0.001);
  ASSERT_EQ(all.size(), 1200u);
  ASSERT_LT(survivors.size(), 1000u);
  for (const auto& d : survivors) {
    ASSERT_TRUE(same(d.frame, all[d.frame.seq - 1].frame)) << "seq " << d.frame.seq;
  }
}

TEST(MocapDeterminism, SwitchingOutliersOnLeavesTheOtherFramesUnchanged) {
  MocapConfig plain;
  plain.seed = 42;
  MocapConfig jumpy = plain;
  jumpy.outlier_probability = 0.1;
  MocapModel a(plain);
  MocapModel b(jumpy);
  const auto clean = test::run_mocap(a, 10.0, 0.001);
  const auto noisy = test::run_mocap(b, 10.0, 0.001);
  ASSERT_EQ(clean.size(), noisy.size());
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (noisy[i].frame.injected_outlier) {
      ++outliers;
      continue;
    }
    ASSERT_TRUE(same(clean[i].frame, noisy[i].frame)) << "frame " << i;
  }
  EXPECT_GT(outliers, 60u);
}

}  // namespace
}  // namespace omni::hal_sim
