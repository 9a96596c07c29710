// PoseImuFilter: latency compensation by replay, queue rules, initialisation, re-anchoring.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "omni/estimator/pose_imu_filter.hpp"

namespace omni::estimator {
namespace {

constexpr std::uint64_t kMs = 1'000'000;

ImuInput rest_imu(std::uint64_t t_ns) {
  ImuInput in;
  in.stamp_ns = t_ns;
  in.gyro_frd_rad_s = Eigen::Vector3d(0.001, -0.002, 0.0005);
  in.accel_frd_m_s2 = Eigen::Vector3d(0.01, 0.02, -kGravityNed);
  return in;
}

PoseInput pose_at(std::uint64_t t_ns, std::uint64_t seq, const Eigen::Vector3d& p) {
  PoseInput pose;
  pose.stamp_ns = t_ns;
  pose.seq = seq;
  pose.position_ned_m = p;
  return pose;
}

FilterConfig quick_init() {
  FilterConfig c;
  c.init_poses = 1;
  return c;
}

// A second at rest with a pose every 8 ms (the last at 992 ms), then nothing but the IMU until
// `until_ms`, its forward specific force off by `drift_m_s2`: a filter whose mocap went away.
// `seq` and `ms` go on from where it stops.
void hover_then_lose_mocap(PoseImuFilter& f, std::uint64_t& seq, std::uint64_t& ms,
                           std::uint64_t until_ms, double drift_m_s2 = 0.0) {
  for (; ms <= 1000; ++ms) {
    if (ms % 8 == 0) f.add_pose(pose_at(ms * kMs, ++seq, Eigen::Vector3d::Zero()));
    f.add_imu(rest_imu(ms * kMs));
  }
  for (; ms <= until_ms; ++ms) {
    ImuInput in = rest_imu(ms * kMs);
    in.accel_frd_m_s2.x() += drift_m_s2;
    f.add_imu(in);
  }
}

TEST(PoseImuFilter, ALatePoseGivesBitForBitTheStateItWouldHaveGivenOnTime) {
  PoseImuFilter a(quick_init()), b(quick_init());
  // The same poses (stamps 0..200 ms every 8 ms), added to `a` when stamped and to `b` 10 ms
  // later (but for the first, which initialises both), then both advanced to 220 ms: b
  // re-propagated every step after each pose, and must agree with a exactly.
  std::uint64_t seq_a = 0, seq_b = 0;
  for (std::uint64_t ms = 0; ms <= 220; ++ms) {
    if (ms <= 200 && ms % 8 == 0) {
      ++seq_a;
      a.add_pose(pose_at(ms * kMs, seq_a, Eigen::Vector3d(0.001 * seq_a, 0.0, -1.0)));
    }
    if (ms == 0) b.add_pose(pose_at(0, ++seq_b, Eigen::Vector3d(0.001, 0.0, -1.0)));
    if (ms >= 18 && ms - 10 <= 200 && (ms - 10) % 8 == 0) {
      ++seq_b;
      b.add_pose(pose_at((ms - 10) * kMs, seq_b, Eigen::Vector3d(0.001 * seq_b, 0.0, -1.0)));
    }
    a.add_imu(rest_imu(ms * kMs));
    b.add_imu(rest_imu(ms * kMs));
  }
  ASSERT_EQ(a.counters().fused, b.counters().fused);
  EXPECT_GT(a.counters().fused, 20u);
  EXPECT_EQ(a.current().x.position_ned_m, b.current().x.position_ned_m);
  EXPECT_EQ(a.current().x.velocity_ned_m_s, b.current().x.velocity_ned_m_s);
  EXPECT_EQ(a.current().x.attitude.coeffs(), b.current().x.attitude.coeffs());
  EXPECT_EQ(a.current().P, b.current().P);
}

// A 200 Hz IMU and mocap at 240 Hz put two poses in one IMU step now and then. The first may be
// fused before the second arrives: the second must go on from the first, as if both had come
// together. Replayed from the step's start, it undid the first.
TEST(PoseImuFilter, TwoPosesInOneImuStepCountWhetherTheyComeTogetherOrApart) {
  PoseImuFilter apart(quick_init()), together(quick_init());
  const auto imu = [&](std::uint64_t ms) {
    apart.add_imu(rest_imu(ms * kMs));
    together.add_imu(rest_imu(ms * kMs));
  };
  apart.add_pose(pose_at(0, 1, Eigen::Vector3d(0, 0, -1)));
  together.add_pose(pose_at(0, 1, Eigen::Vector3d(0, 0, -1)));
  for (std::uint64_t ms = 0; ms <= 10; ms += 5) imu(ms);
  ASSERT_TRUE(apart.initialised());
  // Both in the step from 10 to 15 ms, 2 mm apart, so each one's pull shows.
  const PoseInput a = pose_at(11 * kMs, 2, Eigen::Vector3d(0.002, 0, -1));
  const PoseInput b = pose_at(14 * kMs, 3, Eigen::Vector3d(0.004, 0, -1));
  apart.add_pose(a);
  together.add_pose(a);
  together.add_pose(b);
  imu(15);  // `apart` fuses a alone, `together` both
  apart.add_pose(b);
  imu(20);
  imu(25);
  ASSERT_EQ(together.counters().fused, 2u);
  ASSERT_EQ(apart.counters().fused, 2u);
  EXPECT_EQ(apart.current().x.position_ned_m, together.current().x.position_ned_m);
  EXPECT_EQ(apart.current().x.velocity_ned_m_s, together.current().x.velocity_ned_m_s);
  EXPECT_EQ(apart.current().P, together.current().P);
}

TEST(PoseImuFilter, APoseBetweenTwoImuStampsIsFusedAtItsOwnTime) {
  // A vehicle moving at 1 m/s north: a pose stamped 0.5 ms after an IMU sample must be
  // fused as a position 0.5 mm further on than the one at the sample.
  FilterConfig c = quick_init();
  PoseImuFilter f(c);
  std::uint64_t seq = 0;
  ImuInput imu;
  imu.accel_frd_m_s2 = Eigen::Vector3d(0.0, 0.0, -kGravityNed);
  // Initialise at rest, then fuse a long series of consistent moving poses.
  for (std::uint64_t k = 0; k <= 4000; ++k) {
    const std::uint64_t t_ns = k * kMs;
    if (k % 8 == 0 && k >= 8) {
      const std::uint64_t stamp = t_ns - 8 * kMs + 500'000;  // between two IMU samples
      const double t = static_cast<double>(stamp) * 1e-9;
      f.add_pose(pose_at(stamp, ++seq, Eigen::Vector3d(1.0 * t, 0.0, -1.0)));
    }
    if (k == 0) f.add_pose(pose_at(0, ++seq, Eigen::Vector3d(0.0, 0.0, -1.0)));
    imu.stamp_ns = t_ns;
    f.add_imu(imu);
  }
  const double t_end = 4.0;
  EXPECT_NEAR(f.current().x.velocity_ned_m_s.x(), 1.0, 2e-3);
  EXPECT_NEAR(f.current().x.position_ned_m.x(), t_end, 5e-4);
  EXPECT_EQ(f.counters().gated, 0u);
}

TEST(PoseImuFilter, PosesOlderThanTheHistoryAreStaleAndOutOfOrderOnesAreRefused) {
  FilterConfig c = quick_init();
  c.history_length = 20;
  PoseImuFilter f(c);
  f.add_pose(pose_at(0, 1, Eigen::Vector3d(0, 0, -1)));
  for (std::uint64_t ms = 0; ms <= 50; ++ms) f.add_imu(rest_imu(ms * kMs));
  ASSERT_TRUE(f.initialised());
  EXPECT_EQ(f.add_pose(pose_at(10 * kMs, 2, Eigen::Vector3d(0, 0, -1))), PoseVerdict::kQueued);
  f.add_imu(rest_imu(51 * kMs));
  EXPECT_EQ(f.counters().stale, 1u);
  EXPECT_EQ(f.counters().fused, 0u);
  EXPECT_EQ(f.add_pose(pose_at(9 * kMs, 3, Eigen::Vector3d(0, 0, -1))), PoseVerdict::kNotMonotonic);
  EXPECT_EQ(f.add_pose(pose_at(45 * kMs, 4, Eigen::Vector3d(0, 0, -1))), PoseVerdict::kQueued);
  f.add_imu(rest_imu(52 * kMs));
  EXPECT_EQ(f.counters().fused, 1u);
  EXPECT_EQ(f.counters().not_monotonic, 1u);
}

TEST(PoseImuFilter, InitialisationWaitsForAgreeingPoses) {
  FilterConfig c;
  c.init_poses = 3;
  PoseImuFilter f(c);
  std::uint64_t seq = 0;
  const Eigen::Vector3d here(1.0, 2.0, -1.0);
  // A wild pose between good ones restarts the count.
  const Eigen::Vector3d poses[] = {here, here, here + Eigen::Vector3d(0.5, 0, 0), here, here, here};
  for (int i = 0; i < 6; ++i) {
    f.add_pose(pose_at(static_cast<std::uint64_t>(i) * 8 * kMs, ++seq, poses[i]));
    f.add_imu(rest_imu(static_cast<std::uint64_t>(i) * 8 * kMs));
    if (i < 5) {
      EXPECT_FALSE(f.initialised()) << i;
      EXPECT_EQ(f.status(), EstimateStatus::kUninitialised);
    }
  }
  EXPECT_TRUE(f.initialised());
  EXPECT_EQ(f.counters().resets, 1u);
  EXPECT_LT((f.current().x.position_ned_m - here).norm(), 1e-12);
}

TEST(PoseImuFilter, APersistentJumpReanchorsAfterTheConfiguredRejections) {
  FilterConfig c = quick_init();
  c.reset_after_rejections = 5;
  PoseImuFilter f(c);
  std::uint64_t seq = 0;
  const Eigen::Vector3d a(0, 0, -1), b(2.0, 0, -1);
  std::uint64_t ms = 0;
  for (; ms <= 400; ++ms) {
    if (ms % 8 == 0) f.add_pose(pose_at(ms * kMs, ++seq, a));
    f.add_imu(rest_imu(ms * kMs));
  }
  const std::uint64_t gated_before = f.counters().gated;
  ASSERT_EQ(f.counters().resets, 1u);
  for (int n = 0; n < 5; ++n, ms += 8) {
    f.add_pose(pose_at(ms * kMs, ++seq, b));
    for (std::uint64_t k = 0; k < 8; ++k) f.add_imu(rest_imu((ms + k) * kMs));
    if (n < 4) {
      EXPECT_LT(f.current().x.position_ned_m.x(), 0.01) << n;
    }
  }
  EXPECT_EQ(f.counters().gated - gated_before, 5u);
  EXPECT_EQ(f.counters().resets, 2u);
  EXPECT_NEAR(f.current().x.position_ned_m.x(), 2.0, 1e-3);
  EXPECT_EQ(f.status(), EstimateStatus::kOk);
}

// A minute without poses on the pad, the accelerometer off by 0.2 m/s^2 meanwhile (Motive
// restarted, a warm IMU): the coasted velocity is some 12 m/s wrong when the poses come back.
// Gated against it, the agreeing poses re-anchor the filter, and the velocity comes from them;
// before, it stayed, and every pose was gated again, one re-anchor after another.
TEST(PoseImuFilter, AfterALongOutageTheVelocityComesFromTheReturningPoses) {
  PoseImuFilter f(quick_init());
  std::uint64_t seq = 0;
  const Eigen::Vector3d pad(0, 0, 0);
  std::uint64_t ms = 0;
  hover_then_lose_mocap(f, seq, ms, 61'000, 0.2);
  ASSERT_EQ(f.status(), EstimateStatus::kLost);
  ASSERT_GT(f.current().x.velocity_ned_m_s.norm(), 5.0) << "the outage's coasted velocity";
  const std::uint64_t resets_before = f.counters().resets;
  // Never OK with the drift's velocity: LOST until the returning poses' run gives it.
  std::uint32_t poses_back = 0;
  std::uint32_t poses_back_at_ok = 0;
  double worst_ok_speed = 0.0;
  for (; ms <= 63'000; ++ms) {
    if (ms % 8 == 0) {
      f.add_pose(pose_at(ms * kMs, ++seq, pad));
      ++poses_back;
    }
    f.add_imu(rest_imu(ms * kMs));
    if (f.status() == EstimateStatus::kOk) {
      if (poses_back_at_ok == 0) poses_back_at_ok = poses_back;
      worst_ok_speed = std::max(worst_ok_speed, f.current().x.velocity_ned_m_s.norm());
    } else {
      EXPECT_EQ(poses_back_at_ok, 0u) << "not OK again at ms " << ms;
    }
  }
  EXPECT_EQ(f.status(), EstimateStatus::kOk);
  EXPECT_EQ(poses_back_at_ok, quick_init().reset_after_rejections);
  EXPECT_LT(worst_ok_speed, 0.1) << "OK with a velocity the vehicle at rest does not have";
  EXPECT_LT(f.current().x.position_ned_m.norm(), 0.05);
  // The one after the returning poses' run; none since.
  EXPECT_EQ(f.counters().resets - resets_before, 1u);
  EXPECT_EQ(f.counters().gated, 0u) << "the returning poses are no jump the gate refused";
}

// Back from an outage nothing but the run says the velocity: with a small reset_after_rejections
// the run still spans the 20 ms that takes (two poses 8 ms apart would not).
TEST(PoseImuFilter, AfterAnOutageTheRunSpansLongEnoughToGiveTheVelocity) {
  FilterConfig c = quick_init();
  c.reset_after_rejections = 2;
  PoseImuFilter f(c);
  std::uint64_t seq = 0;
  std::uint64_t ms = 0;
  hover_then_lose_mocap(f, seq, ms, 11'000, 0.5);
  ASSERT_EQ(f.status(), EstimateStatus::kLost);
  ASSERT_GT(f.current().x.velocity_ned_m_s.norm(), 4.0);
  int poses = 0;
  for (; poses < 6 && f.status() != EstimateStatus::kOk; ++poses, ms += 8) {
    f.add_pose(pose_at(ms * kMs, ++seq, Eigen::Vector3d::Zero()));
    for (std::uint64_t j = 0; j < 8; ++j) f.add_imu(rest_imu((ms + j) * kMs));
  }
  ASSERT_EQ(f.status(), EstimateStatus::kOk);
  EXPECT_EQ(poses, 4) << "0, 8, 16 and 24 ms: the first run of 20 ms";
  EXPECT_LT(f.current().x.velocity_ned_m_s.norm(), 0.1);
}

// A vehicle still moving when its poses come back (flying on after the failsafe's outage) makes a
// run as a hovering one does: 8 m/s at 120 Hz is 6.7 cm between poses, past an absolute 5 cm.
TEST(PoseImuFilter, AfterAnOutageAMovingVehicleIsFoundAgainWithItsVelocity) {
  PoseImuFilter f(quick_init());
  std::uint64_t seq = 0;
  std::uint64_t ms = 0;
  hover_then_lose_mocap(f, seq, ms, 3000);
  ASSERT_EQ(f.status(), EstimateStatus::kLost);
  const std::uint64_t back_ms = ms;
  const auto where = [&](std::uint64_t t_ms) {
    return Eigen::Vector3d(10.0 + 8.0 * 1e-3 * static_cast<double>(t_ms - back_ms), 0.0, -1.0);
  };
  for (; ms <= back_ms + 500; ++ms) {
    if ((ms - back_ms) % 8 == 0) f.add_pose(pose_at(ms * kMs, ++seq, where(ms)));
    f.add_imu(rest_imu(ms * kMs));
  }
  ASSERT_EQ(f.status(), EstimateStatus::kOk);
  EXPECT_NEAR(f.current().x.velocity_ned_m_s.x(), 8.0, 0.2);
  EXPECT_NEAR((f.current().x.position_ned_m - where(ms - 1)).norm(), 0.0, 0.05);
}

// The anchor takes the run's last attitude unjudged by the gate: a flipped one (a mislabelled
// marker set) at the right place ends no run, and is never what reads OK.
TEST(PoseImuFilter, AfterAnOutageAFlippedAttitudeEndsNoRun) {
  PoseImuFilter f(quick_init());
  std::uint64_t seq = 0;
  std::uint64_t ms = 0;
  hover_then_lose_mocap(f, seq, ms, 3000);
  ASSERT_EQ(f.status(), EstimateStatus::kLost);
  const Eigen::Quaterniond flipped(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  const std::uint32_t n = quick_init().reset_after_rejections;
  for (std::uint32_t k = 0; k < 3 * n; ++k, ms += 8) {
    PoseInput p = pose_at(ms * kMs, ++seq, Eigen::Vector3d::Zero());
    if (k == n - 1) p.attitude = flipped;
    f.add_pose(p);
    for (std::uint64_t j = 0; j < 8; ++j) f.add_imu(rest_imu((ms + j) * kMs));
    if (f.status() == EstimateStatus::kOk) {
      EXPECT_LT(f.current().x.attitude.angularDistance(Eigen::Quaterniond::Identity()), 0.01)
          << "OK on the flipped pose, " << k + 1 << " poses back";
    }
  }
  EXPECT_EQ(f.status(), EstimateStatus::kOk);
}

// LOST is judged by the IMU's time: a first pose back stamped a mocap latency short of the limit
// is still one after an outage, and no gate takes it for the coasted estimate's.
TEST(PoseImuFilter, APoseBackAfterTheStatusSaidLostIsNoFusionOfTheCoastedEstimate) {
  PoseImuFilter f(quick_init());
  std::uint64_t seq = 0;
  std::uint64_t ms = 0;
  const std::uint64_t last_pose_ms = 992;
  hover_then_lose_mocap(f, seq, ms, last_pose_ms + 1020);
  ASSERT_EQ(f.status(), EstimateStatus::kLost);
  const std::uint64_t fused = f.counters().fused;
  f.add_pose(pose_at((last_pose_ms + 990) * kMs, ++seq, Eigen::Vector3d::Zero()));
  f.add_imu(rest_imu(ms * kMs));
  EXPECT_EQ(f.status(), EstimateStatus::kLost);
  EXPECT_EQ(f.counters().fused, fused) << "fused into the coasted estimate";
}

// Two gated poses 8 ms apart that agree within the 5 cm the re-anchor asks could say 6 m/s: a
// run that short keeps the velocity it had.
TEST(PoseImuFilter, AShortGatedRunReanchorsWithoutTakingItsVelocity) {
  FilterConfig c = quick_init();
  c.reset_after_rejections = 2;
  PoseImuFilter f(c);
  std::uint64_t seq = 0;
  std::uint64_t ms = 0;
  for (; ms <= 400; ++ms) {
    if (ms % 8 == 0) f.add_pose(pose_at(ms * kMs, ++seq, Eigen::Vector3d(0, 0, -1)));
    f.add_imu(rest_imu(ms * kMs));
  }
  const std::uint64_t resets = f.counters().resets;
  for (const double x : {2.0, 2.04}) {
    f.add_pose(pose_at(ms * kMs, ++seq, Eigen::Vector3d(x, 0, -1)));
    for (std::uint64_t k = 0; k < 8; ++k) f.add_imu(rest_imu((ms + k) * kMs));
    ms += 8;
  }
  ASSERT_EQ(f.counters().resets, resets + 1);
  EXPECT_LT(f.current().x.velocity_ned_m_s.norm(), 0.5);
}

TEST(PoseImuFilter, AHoleInTheImuStreamStartsOver) {
  PoseImuFilter f(quick_init());
  f.add_pose(pose_at(0, 1, Eigen::Vector3d(0, 0, -1)));
  f.add_imu(rest_imu(0));
  f.add_imu(rest_imu(1 * kMs));
  ASSERT_TRUE(f.initialised());
  f.add_imu(rest_imu(500 * kMs));
  EXPECT_FALSE(f.initialised());
  EXPECT_EQ(f.counters().imu_gaps, 1u);
  f.add_pose(pose_at(501 * kMs, 2, Eigen::Vector3d(0, 0, -1)));
  f.add_imu(rest_imu(501 * kMs));
  EXPECT_TRUE(f.initialised());
  EXPECT_EQ(f.counters().resets, 2u);
}

// After a hole in the imu stream the filter starts over from the poses that came meanwhile. It
// starts from the newest of them, where it took the third oldest, as old as the hole: a vehicle
// at 1 m/s then started 0.27 m behind, with every fresh pose gated against it.
TEST(PoseImuFilter, AfterAnImuHoleItStartsOverFromTheNewestPose) {
  PoseImuFilter f(FilterConfig{});  // three agreeing poses to initialise, as deployed
  std::uint64_t seq = 0;
  const auto north_at = [](std::uint64_t ms) { return Eigen::Vector3d(1e-3 * ms, 0, -1); };
  for (std::uint64_t ms = 0; ms <= 1000; ++ms) {
    if (ms % 10 == 0) f.add_pose(pose_at(ms * kMs, ++seq, north_at(ms)));
    f.add_imu(rest_imu(ms * kMs));
  }
  ASSERT_TRUE(f.initialised());
  for (std::uint64_t ms = 1010; ms <= 1300; ms += 10)
    f.add_pose(pose_at(ms * kMs, ++seq, north_at(ms)));
  f.add_imu(rest_imu(1301 * kMs));  // 0.3 s without an imu: starts over
  ASSERT_EQ(f.counters().imu_gaps, 1u);
  ASSERT_TRUE(f.initialised());
  EXPECT_NEAR(f.current().x.position_ned_m.x(), 1.3, 0.005);
}

TEST(PoseImuFilter, StatusFollowsTheDataTimeSinceTheLastFusedPose) {
  FilterConfig c = quick_init();
  c.degraded_after_s = 0.05;
  c.lost_after_s = 0.2;
  PoseImuFilter f(c);
  f.add_pose(pose_at(0, 1, Eigen::Vector3d(0, 0, -1)));
  for (std::uint64_t ms = 0; ms <= 300; ++ms) {
    f.add_imu(rest_imu(ms * kMs));
    const EstimateStatus expect = ms <= 50    ? EstimateStatus::kOk
                                  : ms <= 200 ? EstimateStatus::kDegraded
                                              : EstimateStatus::kLost;
    ASSERT_EQ(f.status(), expect) << ms;
  }
}

TEST(PoseImuFilter, BadConfigNamesTheField) {
  FilterConfig c;
  c.gate_nis = -1.0;
  try {
    PoseImuFilter f(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("filter.gate_nis"), std::string::npos) << e.what();
  }
  c = FilterConfig{};
  c.lost_after_s = 0.01;
  EXPECT_NE(validate(c).find("filter.lost_after_s"), std::string::npos);
}

}  // namespace
}  // namespace omni::estimator
