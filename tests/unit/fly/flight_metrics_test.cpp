// Scoring a recorded flight: tracking over the mission phase only, attitude, crashes, latency.
#include "omni/fly/flight_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace omni::fly {
namespace {

constexpr std::uint64_t kMs = 1'000'000;

msg::GroundTruth truth_at(std::uint64_t ms, double x, double z, double roll_rad = 0.0) {
  msg::GroundTruth t;
  t.hdr.stamp_ns = ms * kMs;
  t.position_ned_m = {x, 0.0, z};
  t.attitude_wxyz = {std::cos(roll_rad / 2), std::sin(roll_rad / 2), 0.0, 0.0};
  t.on_ground = z >= 0.0;
  return t;
}

msg::TrajectorySetpoint reference_at(std::uint64_t ms, double x, double z) {
  msg::TrajectorySetpoint r;
  r.hdr.origin_ns = ms * kMs;
  r.position_ned_m = {x, 0.0, z};
  return r;
}

TEST(FlightMetrics, TrackingAndAttitudeCountOnlyTheMissionPhase) {
  FlightRecord r;
  for (std::uint64_t k = 0; k < 300; ++k) {
    // 3 cm off during the mission (100..199 ms), 1 m off and rolled 30 deg outside it.
    const bool in = k >= 100 && k < 200;
    r.truth.push_back(truth_at(k, in ? 1.03 : 2.0, -1.0, in ? 0.01 : 0.5));
    r.reference.push_back(reference_at(k, 1.0, -1.0));
  }
  r.mission_start_ns = 100 * kMs;
  r.mission_end_ns = 199 * kMs;
  const FlightMetrics m = score(r);
  EXPECT_EQ(m.tracked_samples, 100u);
  EXPECT_NEAR(m.pos_rms_m, 0.03, 1e-9);
  EXPECT_NEAR(m.pos_max_m, 0.03, 1e-9);
  EXPECT_NEAR(m.max_abs_roll_deg, 0.01 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(m.rms_tilt_deg, 0.01 * 180 / M_PI, 1e-6);
  EXPECT_FALSE(m.crashed);
}

// A flight that failed during its mission (a crash, a timeout, Ctrl-C) is scored from the
// mission's start to the end of what was recorded, not reported as perfect tracking.
TEST(FlightMetrics, AMissionThatNeverEndedIsScoredToTheEndOfTheRecording) {
  FlightRecord r;
  for (std::uint64_t k = 0; k < 300; ++k) {
    r.truth.push_back(truth_at(k, k < 200 ? 1.0 : 2.0, -1.0, k < 200 ? 0.0 : 0.2));
    r.reference.push_back(reference_at(k, 1.0, -1.0));
  }
  r.mission_start_ns = 100 * kMs;
  const FlightMetrics m = score(r);
  EXPECT_EQ(m.tracked_samples, 200u);
  EXPECT_NEAR(m.pos_max_m, 1.0, 1e-9);
  EXPECT_NEAR(m.pos_rms_m, std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(m.max_abs_roll_deg, 0.2 * 180 / M_PI, 1e-9);
}

// A lockstep recording with a mission from 100 ms to 1.9 s, and nothing recorded yet.
FlightRecord lossless_mission() {
  FlightRecord r;
  r.lossless = true;
  r.mission_start_ns = 100 * kMs;
  r.mission_end_ns = 1900 * kMs;
  return r;
}

// Tracking, attitude and the crash check come from ground_truth: a mission it did not cover
// (the recording matched the physics late, the stream was lost) is said to be unscored rather
// than reported as flown cleanly.
TEST(FlightMetrics, AMissionGroundTruthDidNotCoverIsUnscoredSayingWhere) {
  FlightRecord r = lossless_mission();
  for (std::uint64_t k = 0; k < 2000; ++k) r.reference.push_back(reference_at(k, 1.0, -1.0));
  EXPECT_EQ(score(r).unscored_reason, "no ground_truth over the mission");

  // Heard only from 1.5 s on, as when the recorder matched late.
  for (std::uint64_t k = 1500; k < 2000; ++k) r.truth.push_back(truth_at(k, 1.0, -1.0));
  EXPECT_EQ(score(r).unscored_reason, "no ground_truth from 0.000 s to 1.400 s of the mission");

  // Whole but for 300 ms in the middle.
  r.truth.clear();
  for (std::uint64_t k = 0; k < 2000; ++k) {
    if (k < 1000 || k >= 1300) r.truth.push_back(truth_at(k, 1.0, -1.0));
  }
  EXPECT_EQ(score(r).unscored_reason, "no ground_truth from 0.899 s to 1.200 s of the mission");

  // Gone before the mission's end.
  r.truth.clear();
  for (std::uint64_t k = 0; k < 1600; ++k) r.truth.push_back(truth_at(k, 1.0, -1.0));
  EXPECT_EQ(score(r).unscored_reason, "no ground_truth from 1.499 s to 1.800 s of the mission");

  // In real time a best-effort recorder may fall behind and lose samples the physics sent: a
  // stretch without is no reason there, a mission with none at all still is.
  r.lossless = false;
  EXPECT_EQ(score(r).unscored_reason, "");
  r.truth.clear();
  EXPECT_EQ(score(r).unscored_reason, "no ground_truth over the mission");
}

TEST(FlightMetrics, AMissionWithNoReferenceToTrackIsUnscored) {
  FlightRecord r = lossless_mission();
  for (std::uint64_t k = 0; k < 2000; ++k) r.truth.push_back(truth_at(k, 1.0, -1.0));
  EXPECT_EQ(score(r).unscored_reason, "no trajectory_reference for the mission's ground_truth");
  r.reference.push_back(reference_at(500, 1.0, -1.0));
  EXPECT_EQ(score(r).unscored_reason, "");
}

TEST(FlightMetrics, AMissionCoveredAtAnyStepRateIsScored) {
  FlightRecord r = lossless_mission();
  // Every 4 ms (the PX4 emulator's 250 Hz), arriving out of order in pairs as best effort may.
  for (std::uint64_t k = 0; k < 2000; k += 8) {
    r.truth.push_back(truth_at(k + 4, 1.0, -1.0));
    r.truth.push_back(truth_at(k, 1.0, -1.0));
  }
  for (std::uint64_t k = 0; k < 2000; ++k) r.reference.push_back(reference_at(k, 1.0, -1.0));
  EXPECT_EQ(score(r).unscored_reason, "");
  // A mission that never ended is judged up to its last sample.
  r.mission_end_ns = 0;
  EXPECT_EQ(score(r).unscored_reason, "");
  // No mission, nothing to cover.
  r.mission_start_ns = 0;
  r.truth.clear();
  EXPECT_EQ(score(r).unscored_reason, "");
}

TEST(FlightMetrics, WithoutAMissionThereIsNothingToTrack) {
  FlightRecord r;
  r.truth.push_back(truth_at(0, 5.0, -1.0));
  r.reference.push_back(reference_at(0, 0.0, -1.0));
  EXPECT_EQ(score(r).tracked_samples, 0u);
}

TEST(FlightMetrics, AHardTouchdownATipOverAndNanAreCrashes) {
  FlightRecord hard;
  hard.truth.push_back(truth_at(0, 0, -0.01));
  hard.truth.back().velocity_ned_m_s[2] = 3.0;
  hard.truth.push_back(truth_at(1, 0, 0.0));
  EXPECT_TRUE(score(hard).crashed);
  EXPECT_NEAR(score(hard).max_touchdown_speed_m_s, 3.0, 1e-12);

  FlightRecord soft = hard;
  soft.truth[0].velocity_ned_m_s[2] = 0.6;
  EXPECT_FALSE(score(soft).crashed);

  FlightRecord tipped;
  tipped.truth.push_back(truth_at(0, 0, -1.0, 80 * M_PI / 180));
  EXPECT_EQ(score(tipped).crash_reason, "tipped over");

  FlightRecord nan;
  nan.truth.push_back(truth_at(0, std::nan(""), -1.0));
  EXPECT_TRUE(score(nan).crashed);
}

TEST(FlightMetrics, LatencyPercentilesAndSaturationFraction) {
  FlightRecord r;
  for (std::uint64_t i = 1; i <= 1000; ++i) r.latency_ns.push_back(i * 1000);
  r.mission_start_ns = 1;
  r.mission_end_ns = 1000;
  for (std::uint64_t i = 0; i < 10; ++i) {
    msg::AllocatorStatus s;
    s.hdr.origin_ns = 10 + i;
    s.saturated = i < 3;
    r.allocator.push_back(s);
  }
  const FlightMetrics m = score(r);
  EXPECT_NEAR(m.latency_us.p50, 500.0, 1.0);
  EXPECT_NEAR(m.latency_us.p99, 990.0, 1.0);
  EXPECT_EQ(m.latency_us.max, 1000.0);
  EXPECT_NEAR(m.saturated_fraction, 0.3, 1e-12);
}

// What a swap flew: the first status stamped after its ack, whatever order the statuses arrived in;
// an allocator that dropped the swap goes on naming itself.
TEST(FlightMetrics, TheAllocatorAfterASwapIsTheOneItsNextStatusNames) {
  const auto status = [](std::uint64_t ms, const char* name) {
    msg::AllocatorStatus st;
    st.hdr.stamp_ns = ms * kMs;
    st.allocator.assign(name);
    return st;
  };
  std::vector<msg::AllocatorStatus> rec{status(9, "pseudo_inverse"), status(10, "pseudo_inverse"),
                                        status(12, "pseudo_inverse"), status(11, "constrained")};
  EXPECT_EQ(allocator_after(rec, 10 * kMs), "constrained");
  EXPECT_EQ(allocator_after(rec, 11 * kMs), "pseudo_inverse");
  EXPECT_EQ(allocator_after(rec, 12 * kMs), "") << "nothing after it";
}

TEST(FlightMetrics, EulerAnglesFollowPx4sZyxConvention) {
  const double yaw = 0.7, pitch = 0.2, roll = -0.3;
  // q = qz(yaw) * qy(pitch) * qx(roll)
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cp = std::cos(pitch / 2),
               sp = std::sin(pitch / 2), cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const std::array<double, 4> q = {cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr,
                                   cy * sp * cr + sy * cp * sr, sy * cp * cr - cy * sp * sr};
  const EulerDeg e = euler_deg(q);
  EXPECT_NEAR(e.roll, roll * 180 / M_PI, 1e-9);
  EXPECT_NEAR(e.pitch, pitch * 180 / M_PI, 1e-9);
  EXPECT_NEAR(e.yaw, yaw * 180 / M_PI, 1e-9);
}

}  // namespace
}  // namespace omni::fly
