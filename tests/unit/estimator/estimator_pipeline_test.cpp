// EstimatorPipeline on wire types: one answer per imu, input checks, clock changes, lockstep
// pairing by mocap_seq, and the status cadence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "omni/estimator/estimator_pipeline.hpp"

namespace omni::estimator {
namespace {

constexpr std::uint64_t kMs = 1'000'000;
constexpr std::uint32_t kClock = 9;

class Collect : public PipelineSink {
 public:
  void state(const msg::VehicleState& s) override { states.push_back(s); }
  void status(const msg::EstimatorStatus& s) override { statuses.push_back(s); }
  void rejected(const char* what, const char* reason) override {
    rejections.emplace_back(std::string(what) + ": " + reason);
  }
  std::vector<msg::VehicleState> states;
  std::vector<msg::EstimatorStatus> statuses;
  std::vector<std::string> rejections;
};

msg::Imu imu_at(std::uint64_t t_ns, std::uint64_t seq, std::uint64_t mocap_seq = 0,
                std::uint32_t clock = kClock) {
  msg::Imu imu{};
  imu.hdr = {t_ns, t_ns, seq, clock};
  imu.gyro_frd_rad_s[0] = 0.001;
  imu.accel_frd_m_s2[2] = -9.80665;
  imu.mocap_seq = mocap_seq;
  return imu;
}

msg::MocapPose pose_at(std::uint64_t t_ns, std::uint64_t seq, double north = 0.0,
                       std::uint32_t clock = kClock) {
  msg::MocapPose p{};
  p.hdr = {t_ns, t_ns, seq, clock};
  p.position_ned_m[0] = north;
  p.position_ned_m[2] = -1.0;
  p.attitude_wxyz[0] = 1.0;
  p.tracking_valid = true;
  p.mean_error_m = 0.0005;
  return p;
}

// 1 kHz imu, a pose every 8 ms published before the step's imu, `ms` steps from `t0_ms`.
void feed(EstimatorPipeline& p, PipelineSink& sink, std::uint64_t t0_ms, std::uint64_t ms,
          std::uint64_t& imu_seq, std::uint64_t& pose_seq, std::uint32_t clock = kClock) {
  for (std::uint64_t k = t0_ms; k < t0_ms + ms; ++k) {
    if (k % 8 == 0) p.on_mocap(pose_at(k * kMs, ++pose_seq, 0.0, clock), sink);
    p.on_imu(imu_at(k * kMs, ++imu_seq, pose_seq, clock), sink);
  }
}

// A pipeline already fed `ms` steps of a vehicle at rest, with the counts to go on feeding it.
struct Fed {
  EstimatorPipeline est;
  Collect sink;
  std::uint64_t imu_seq = 0;
  std::uint64_t pose_seq = 0;
  explicit Fed(std::uint64_t ms, bool lockstep = false) : est({}, lockstep) { more(0, ms); }
  void more(std::uint64_t t0_ms, std::uint64_t ms, std::uint32_t clock = kClock) {
    feed(est, sink, t0_ms, ms, imu_seq, pose_seq, clock);
  }
};

// How many imu of a new clock, 1 ms apart, it takes to be followed: a run clock_takeover_imu long
// and clock_takeover_span_ns wide.
std::uint64_t takeover_imu() {
  const PipelineConfig c;
  return std::max<std::uint64_t>(c.clock_takeover_imu, c.clock_takeover_span_ns / kMs + 1);
}

bool all_finite(const msg::VehicleState& s) {
  for (double v : s.position_ned_m)
    if (!std::isfinite(v)) return false;
  for (double v : s.velocity_ned_m_s)
    if (!std::isfinite(v)) return false;
  for (double v : s.attitude_wxyz)
    if (!std::isfinite(v)) return false;
  for (double v : s.angular_velocity_frd_rad_s)
    if (!std::isfinite(v)) return false;
  return true;
}

// One pose refused as too far ahead and nothing else: no good pose after it was refused as older,
// and the estimate is the clean run's.
void expect_only_a_pose_refused_ahead(const EstimatorPipeline& dirty, const Collect& clean_sink,
                                      const Collect& dirty_sink) {
  EXPECT_EQ(dirty.counters().mocap_rejected, 1u);
  ASSERT_EQ(dirty_sink.rejections.size(), 1u);
  EXPECT_EQ(dirty_sink.rejections[0], "mocap_pose: stamp too far ahead of the imu");
  EXPECT_EQ(dirty.filter().counters().not_monotonic, 0u);
  EXPECT_EQ(0, std::memcmp(clean_sink.states.back().position_ned_m.data(),
                           dirty_sink.states.back().position_ned_m.data(), sizeof(double) * 3));
}

// Two pipelines fed the same 200 ms: `clean` goes on as it was, `dirty` is given bad input, and
// the two must agree on what the bad input should not have changed.
class EstimatorPipelineBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    feed(clean, clean_sink, 0, 200, ci, cp);
    feed(dirty, dirty_sink, 0, 200, di, dp);
  }
  EstimatorPipeline clean, dirty;
  Collect clean_sink, dirty_sink;
  std::uint64_t ci = 0, cp = 0, di = 0, dp = 0;
};

TEST(EstimatorPipeline, AnswersEveryImuCarryingItsOriginEvenUninitialised) {
  EstimatorPipeline est;
  Collect sink;
  for (std::uint64_t k = 1; k <= 5; ++k) {
    msg::Imu imu = imu_at(k * 1000, k);
    imu.hdr.origin_ns = k * 1000 + 7;
    est.on_imu(imu, sink);
    ASSERT_EQ(sink.states.size(), k);
    const msg::VehicleState& s = sink.states.back();
    EXPECT_EQ(s.hdr.origin_ns, imu.hdr.origin_ns);
    EXPECT_EQ(s.hdr.stamp_ns, imu.hdr.stamp_ns);
    EXPECT_EQ(s.hdr.clock_id, kClock);
    EXPECT_EQ(s.hdr.seq, k);
    EXPECT_EQ(s.status, msg::ESTIMATE_UNINITIALISED);
    EXPECT_EQ(s.attitude_wxyz[0], 1.0);
  }
}

// The controller follows one estimator by it (a second one started beside the flying one).
TEST(EstimatorPipeline, EveryStateCarriesTheEstimatorsSourceId) {
  PipelineConfig config;
  config.source_id = 0x1234;
  EstimatorPipeline est(config);
  Collect sink;
  est.on_imu(imu_at(1000, 1), sink);
  ASSERT_EQ(sink.states.size(), 1u);
  EXPECT_EQ(sink.states.back().status, msg::ESTIMATE_UNINITIALISED);
  EXPECT_EQ(sink.states.back().source_id, 0x1234u);
  std::uint64_t imu_seq = 1, pose_seq = 0;
  feed(est, sink, 1, 200, imu_seq, pose_seq);
  EXPECT_EQ(sink.states.back().status, msg::ESTIMATE_OK);
  EXPECT_EQ(sink.states.back().source_id, 0x1234u);
}

TEST(EstimatorPipeline, InitialisesFromPosesAndReportsOk) {
  Fed f(100);
  const msg::VehicleState& s = f.sink.states.back();
  EXPECT_EQ(s.status, msg::ESTIMATE_OK);
  EXPECT_EQ(s.reset_count, 1u);
  EXPECT_NEAR(s.position_ned_m[2], -1.0, 1e-3);
  EXPECT_GT(s.position_var_m2[0], 0.0);
  EXPECT_NEAR(s.angular_velocity_frd_rad_s[0], 0.001, 1e-3);
  EXPECT_EQ(f.sink.states.size(), 100u);
}

TEST_F(EstimatorPipelineBadInput, BadInputsAreRejectedCountedAndLeaveTheEstimateAlone) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t t = 199 * kMs;

  msg::Imu bad = imu_at(t + 500'000, ++di, dp);
  bad.gyro_frd_rad_s[1] = nan;
  dirty.on_imu(bad, dirty_sink);
  bad = imu_at(t + 600'000, ++di, dp);
  bad.accel_frd_m_s2[0] = std::numeric_limits<double>::infinity();
  dirty.on_imu(bad, dirty_sink);
  bad = imu_at(t + 700'000, ++di, dp);
  bad.gyro_frd_rad_s[2] = 100.0;  // beyond any gyro's full scale
  dirty.on_imu(bad, dirty_sink);
  dirty.on_imu(imu_at(t - kMs, ++di, dp), dirty_sink);  // stamp goes back
  dirty.on_imu(imu_at(t, ++di, dp), dirty_sink);        // stamp repeats
  EXPECT_EQ(dirty.counters().imu_rejected, 5u);

  msg::MocapPose p = pose_at(t - 3 * kMs, ++dp);
  p.position_ned_m[1] = nan;
  dirty.on_mocap(p, dirty_sink);
  p = pose_at(t - 3 * kMs, ++dp);
  p.attitude_wxyz[0] = 0.9;  // |q| = 0.9
  dirty.on_mocap(p, dirty_sink);
  p = pose_at(t - 3 * kMs, ++dp);
  p.position_ned_m[0] = 1e5;  // absurd for an indoor mocap volume
  dirty.on_mocap(p, dirty_sink);
  p = pose_at(t - 50 * kMs, ++dp);  // older than the last pose
  dirty.on_mocap(p, dirty_sink);
  p = pose_at(t + 10'000 * kMs, ++dp);  // ten seconds in the future of the imu
  dirty.on_mocap(p, dirty_sink);
  EXPECT_EQ(dirty.counters().mocap_rejected, 4u) << "the one from the future waits for an imu";

  // One answer per imu, bad ones included, every one finite.
  EXPECT_EQ(dirty_sink.states.size(), 205u);
  for (const auto& s : dirty_sink.states) ASSERT_TRUE(all_finite(s));
  // The filter never saw them: the next good imu gives the clean run's state exactly.
  clean.on_imu(imu_at(t + kMs, ++ci, cp), clean_sink);
  dirty.on_imu(imu_at(t + kMs, ++di, dp), dirty_sink);
  EXPECT_EQ(dirty.counters().mocap_rejected, 5u);
  EXPECT_EQ(dirty.rejected_total(), 10u);
  EXPECT_EQ(dirty_sink.rejections.size(), 10u);
  EXPECT_EQ(0, std::memcmp(clean_sink.states.back().position_ned_m.data(),
                           dirty_sink.states.back().position_ned_m.data(), sizeof(double) * 3));
  EXPECT_EQ(0, std::memcmp(clean_sink.states.back().attitude_wxyz.data(),
                           dirty_sink.states.back().attitude_wxyz.data(), sizeof(double) * 4));
}

// One imu stamped far in the future is refused like any bad imu; the imus after it are fused, as
// if it had never come. Taken at its word it would make every later imu look old.
TEST_F(EstimatorPipelineBadInput, OneImuFromTheFarFutureIsRefusedAndTheNextOnesFused) {
  dirty.on_imu(imu_at(1'000'000'000'000'000'000ULL, ++di, dp), dirty_sink);
  ASSERT_EQ(dirty.counters().imu_rejected, 1u);
  ASSERT_EQ(dirty_sink.rejections.size(), 1u);
  EXPECT_NE(dirty_sink.rejections[0].find("too far ahead"), std::string::npos)
      << dirty_sink.rejections[0];
  feed(clean, clean_sink, 200, 300, ci, cp);
  feed(dirty, dirty_sink, 200, 300, di, dp);
  EXPECT_EQ(dirty.counters().imu_rejected, 1u);
  EXPECT_EQ(0, std::memcmp(clean_sink.states.back().position_ned_m.data(),
                           dirty_sink.states.back().position_ned_m.data(), sizeof(double) * 3));
  EXPECT_EQ(0, std::memcmp(clean_sink.states.back().attitude_wxyz.data(),
                           dirty_sink.states.back().attitude_wxyz.data(), sizeof(double) * 4));
}

// A pose before the first imu has no imu to be held to. One from a wrong clock, far in the
// future, is refused when the first imu comes, and the poses after it are fused as if it had
// never come; taken, it would make every later pose look old.
TEST(EstimatorPipeline, AFarFuturePoseBeforeTheFirstImuIsRefusedWhenTheImuComes) {
  EstimatorPipeline clean, dirty;
  Collect clean_sink, dirty_sink;
  dirty.on_mocap(pose_at(3'600'000 * kMs, 1), dirty_sink);  // an hour ahead
  EXPECT_TRUE(dirty_sink.rejections.empty()) << "judged only once an imu gives the time";
  std::uint64_t ci = 0, cp = 1, di = 0, dp = 1;
  feed(clean, clean_sink, 1, 200, ci, cp);
  feed(dirty, dirty_sink, 1, 200, di, dp);
  ASSERT_EQ(dirty_sink.states.back().status, msg::ESTIMATE_OK);
  expect_only_a_pose_refused_ahead(dirty, clean_sink, dirty_sink);
}

// In flight, one pose stamped half a second ahead of the imu (a glitched clock) is refused by the
// next imu, 0.1 s being the lead allowed. Taken, it would sit in the filter's queue until the imu
// caught up, and every good pose meanwhile would be refused as older than it: half a second with
// no measurement.
TEST_F(EstimatorPipelineBadInput,
       APoseHalfASecondAheadInFlightIsRefusedAndTheGoodOnesAfterItFused) {
  dirty.on_mocap(pose_at(700 * kMs, ++dp, 0.3), dirty_sink);
  feed(clean, clean_sink, 200, 300, ci, cp);
  feed(dirty, dirty_sink, 200, 300, di, dp);
  expect_only_a_pose_refused_ahead(dirty, clean_sink, dirty_sink);
}

// The poses before the first imu, within the lead, all count: three agreeing ones initialise the
// filter on that very imu, as they did when they went straight to the filter.
// A pose too late for the filter's history (here 350 ms behind the imu, which the filter keeps
// 256 ms of) cannot be placed, and is dropped: refused like any other pose, counted in health and
// status, and said. Before, only the filter's own counter knew.
TEST(EstimatorPipeline, APoseOlderThanTheHistoryIsRefusedAndCounted) {
  Fed f(200);
  const auto before = f.est.rejected_total();
  for (std::uint64_t ms = 200; ms < 600; ++ms) f.est.on_imu(imu_at(ms * kMs, ++f.imu_seq), f.sink);
  f.est.on_mocap(pose_at(250 * kMs, ++f.pose_seq), f.sink);
  f.est.on_imu(imu_at(600 * kMs, ++f.imu_seq), f.sink);
  EXPECT_EQ(f.est.filter().counters().stale, 1u);
  EXPECT_EQ(f.est.rejected_total(), before + 1);
  ASSERT_FALSE(f.sink.rejections.empty());
  EXPECT_EQ(f.sink.rejections.back(), "mocap_pose: older than the filter's history");
  for (std::uint64_t ms = 601; ms <= 700; ++ms) f.est.on_imu(imu_at(ms * kMs, ++f.imu_seq), f.sink);
  ASSERT_FALSE(f.sink.statuses.empty());
  EXPECT_EQ(f.sink.statuses.back().rejected_count, 1u);
}

// During a hole in the imu stream good poses lead the newest imu by the hole. They wait for the
// next imu to judge them, as poses before the first imu do, and the filter starts over from the
// newest of them. Refused at once as too far ahead, they left it to start over 0.2 s behind.
TEST(EstimatorPipeline, PosesDuringAnImuHoleAreJudgedByTheNextImuAndStartItOver) {
  EstimatorPipeline est;
  Collect sink;
  std::uint64_t imu_seq = 0, pose_seq = 0;
  const auto north = [](std::uint64_t ms) { return 1e-3 * static_cast<double>(ms); };  // 1 m/s
  for (std::uint64_t ms = 0; ms <= 1000; ++ms) {
    if (ms % 8 == 0) est.on_mocap(pose_at(ms * kMs, ++pose_seq, north(ms)), sink);
    est.on_imu(imu_at(ms * kMs, ++imu_seq), sink);
  }
  ASSERT_EQ(sink.states.back().status, msg::ESTIMATE_OK);
  for (std::uint64_t ms = 1008; ms <= 1296; ms += 8)
    est.on_mocap(pose_at(ms * kMs, ++pose_seq, north(ms)), sink);
  est.on_imu(imu_at(1300 * kMs, ++imu_seq), sink);  // 0.3 s after the last: the filter restarts
  EXPECT_TRUE(sink.rejections.empty()) << sink.rejections.front();
  EXPECT_EQ(est.filter().counters().imu_gaps, 1u);
  EXPECT_NEAR(sink.states.back().position_ned_m[0], north(1296), 0.005);
}

TEST(EstimatorPipeline, PosesBeforeTheFirstImuInitialiseOnIt) {
  EstimatorPipeline est;
  Collect sink;
  for (std::uint64_t k = 1; k <= 3; ++k) est.on_mocap(pose_at(k * kMs, k), sink);
  est.on_imu(imu_at(4 * kMs, 1, 3), sink);
  EXPECT_TRUE(sink.rejections.empty());
  ASSERT_EQ(sink.states.size(), 1u);
  EXPECT_EQ(sink.states[0].status, msg::ESTIMATE_OK);
  EXPECT_NEAR(sink.states[0].position_ned_m[2], -1.0, 1e-9);
}

// Motive streaming before the HAL's first imu (the usual start on the vehicle): its poses, on this
// computer's clock, have no clock_id to take yet. They are dropped and counted; they name no
// clock, which had the first imu refuse every one of them as on another clock, and then the
// poses after it take the imu's.
TEST(EstimatorPipeline, LocalPosesBeforeTheFirstImuAreDroppedNotRefused) {
  EstimatorPipeline est;
  Collect sink;
  for (std::uint64_t k = 1; k <= 3; ++k) est.on_local_pose(pose_at(k * kMs, k, 0.0, 0), sink);
  EXPECT_EQ(est.counters().local_before_imu, 3u);
  std::uint64_t pose_seq = 3;
  for (std::uint64_t k = 4; k < 200; ++k) {
    if (k % 8 == 0) est.on_local_pose(pose_at(k * kMs, ++pose_seq, 0.0, 0), sink);
    est.on_imu(imu_at(k * kMs, k, 0), sink);
  }
  EXPECT_TRUE(sink.rejections.empty()) << sink.rejections.front();
  EXPECT_EQ(est.counters().mocap_rejected, 0u);
  EXPECT_EQ(est.counters().clock_changes, 0u);
  EXPECT_EQ(est.clock_id(), kClock);
  EXPECT_EQ(sink.states.back().status, msg::ESTIMATE_OK);
}

// The first sample of all names the clock; a pose that waits for its imu on a clock the imu then
// does not name belonged to another time base and is refused, counted, not fused.
TEST(EstimatorPipeline, APoseWaitingForAnImuOnAnotherClockIsRefused) {
  EstimatorPipeline est;
  Collect sink;
  est.on_mocap(pose_at(0, 1, 0.0, kClock + 1), sink);
  std::uint64_t i = 0, p = 0;
  feed(est, sink, 1, 200, i, p);
  EXPECT_EQ(est.counters().mocap_rejected, 1u);
  ASSERT_EQ(sink.rejections.size(), 1u);
  EXPECT_EQ(sink.rejections[0], "mocap_pose: clock_id is not the imu's");
  EXPECT_EQ(est.clock_id(), kClock);
  EXPECT_EQ(sink.states.back().status, msg::ESTIMATE_OK);
}

TEST(EstimatorPipeline, TrackingInvalidPosesAreNotFusedNorCountedAsErrors) {
  EstimatorPipeline est;
  Collect sink;
  for (std::uint64_t k = 0; k < 100; ++k) {
    if (k % 8 == 0) {
      msg::MocapPose p = pose_at(k * kMs, k / 8 + 1);
      p.tracking_valid = false;
      est.on_mocap(p, sink);
    }
    est.on_imu(imu_at(k * kMs, k + 1), sink);
  }
  EXPECT_EQ(sink.states.back().status, msg::ESTIMATE_UNINITIALISED);
  EXPECT_EQ(est.counters().mocap_not_tracked, 13u);
  EXPECT_EQ(est.rejected_total(), 0u);
}

// A new HAL: its stamps restart near zero, which would otherwise be "going back". Its clock is
// taken once clock_takeover_imu of its imu came with none on the old clock among them; the ones
// before are refused, and in real time not answered.
TEST(EstimatorPipeline, ANewClockIdStartsOverOnceItsImuComeAlone) {
  Fed f(100);
  ASSERT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  const std::size_t answered = f.sink.states.size();
  const std::uint64_t needed = takeover_imu();
  for (std::uint64_t k = 1; k < needed; ++k) {
    f.est.on_imu(imu_at(k * kMs, k, 0, kClock + 1), f.sink);
  }
  EXPECT_EQ(f.sink.states.size(), answered);
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  EXPECT_EQ(f.est.counters().imu_other_clock, needed - 1);
  EXPECT_EQ(f.est.rejected_total(), needed - 1);
  f.est.on_imu(imu_at(needed * kMs, needed, 0, kClock + 1), f.sink);
  EXPECT_EQ(f.est.counters().clock_changes, 1u);
  ASSERT_EQ(f.sink.states.size(), answered + 1);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_UNINITIALISED);
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock + 1);
  EXPECT_EQ(f.est.counters().imu_rejected, 0u);
  f.imu_seq = needed;
  f.pose_seq = 0;
  f.more(needed + 1, 100, kClock + 1);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  EXPECT_EQ(f.sink.states.back().reset_count, 2u);
}

// A second HAL started beside the flying one (hal-sim run by hand on the vehicle's domain): the
// two interleave, so the second never has clock_takeover_imu imu in a row, even at 19 of its own
// to each of the first's. Its imu are refused and counted, and the filter flies on the first's,
// where it restarted at every switch between the two.
TEST(EstimatorPipeline, ASecondHalsImuBesideTheFirstAreRefusedAndTheFilterFliesOn) {
  Fed f(100);
  ASSERT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  const std::uint32_t resets = f.sink.states.back().reset_count;
  const std::uint64_t per_step = PipelineConfig{}.clock_takeover_imu - 1;
  std::uint64_t other_seq = 0;
  for (std::uint64_t t = 100; t < 300; ++t) {
    for (std::uint64_t n = 0; n < per_step; ++n) {
      ++other_seq;
      f.est.on_imu(imu_at(other_seq * kMs / 4, other_seq, 0, kClock + 1), f.sink);
    }
    f.more(t, 1);
  }
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  EXPECT_EQ(f.est.counters().imu_other_clock, other_seq);
  EXPECT_EQ(f.sink.states.size(), 300u) << "one answer per imu of the followed HAL, none other";
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  EXPECT_EQ(f.sink.states.back().reset_count, resets);
  ASSERT_FALSE(f.sink.rejections.empty());
  EXPECT_EQ(f.sink.rejections.back().rfind("imu: clock_id not taken over", 0), 0u)
      << f.sink.rejections.back();
}

// Nor does an imu that fails its own checks: on another clock it is refused like any bad imu, and
// the filter flies on, where one malformed sample restarted it in flight.
TEST(EstimatorPipeline, ABadImuOnAnotherClockIsRefusedAndDoesNotStartOver) {
  Fed f(100);
  ASSERT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  const std::uint32_t resets = f.sink.states.back().reset_count;
  msg::Imu bad = imu_at(1 * kMs, 1, 0, kClock + 1);
  bad.gyro_frd_rad_s[0] = std::numeric_limits<double>::quiet_NaN();
  f.est.on_imu(bad, f.sink);
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  EXPECT_EQ(f.est.counters().imu_rejected, 1u);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  f.more(100, 20);
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  EXPECT_EQ(f.sink.states.back().reset_count, resets);
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock);
}

// Only the HAL's imu names the time base: a pose on another clock (a second mocap source, a
// process left over from another run) is refused and counted, and the filter flies on.
TEST(EstimatorPipeline, APoseOnAnotherClockIsRefusedAndDoesNotStartOver) {
  Fed f(100);
  ASSERT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  const std::uint32_t resets = f.sink.states.back().reset_count;
  std::uint64_t stranger_seq = 0;
  for (std::uint64_t t = 100; t < 200; t += 20) {
    f.est.on_mocap(pose_at(5 * kMs, ++stranger_seq, 3.0, kClock + 5), f.sink);
    f.more(t, 20);
  }
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  EXPECT_EQ(f.sink.states.back().reset_count, resets);
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock);
  EXPECT_NEAR(f.sink.states.back().position_ned_m[0], 0.0, 0.05) << "the stranger's 3 m unused";
  // Each stranger pose but the newest, which is kept in case an imu on its clock follows.
  EXPECT_EQ(f.est.counters().mocap_rejected, 4u);
  ASSERT_FALSE(f.sink.rejections.empty());
  EXPECT_EQ(f.sink.rejections.back(), "mocap_pose: clock_id is not the imu's");
}

TEST(EstimatorPipeline, StatusGoesOutAtTenHertzOfDataTime) {
  Fed f(1000);
  EXPECT_EQ(f.sink.statuses.size(), 10u);
  const msg::EstimatorStatus& st = f.sink.statuses.back();
  EXPECT_EQ(st.hdr.stamp_ns, 900 * kMs);
  EXPECT_EQ(st.status, msg::ESTIMATE_OK);
  EXPECT_GT(st.fused_count, 100u);
  EXPECT_EQ(st.reset_count, 1u);
  EXPECT_GE(st.mocap_age_s, 0.0);
  EXPECT_LT(st.mocap_age_s, 0.009);
}

TEST(EstimatorPipelineLockstep, AnImuWaitsForTheMocapPoseItNames) {
  EstimatorPipeline est({}, /*lockstep=*/true);
  Collect sink;
  est.on_imu(imu_at(0, 1, /*mocap_seq=*/1), sink);
  est.on_imu(imu_at(kMs, 2, 1), sink);
  EXPECT_TRUE(sink.states.empty());
  EXPECT_EQ(est.counters().held, 2u);
  est.on_mocap(pose_at(0, 1), sink);
  ASSERT_EQ(sink.states.size(), 2u);
  EXPECT_EQ(sink.states[0].hdr.stamp_ns, 0u);
  EXPECT_EQ(sink.states[1].hdr.stamp_ns, kMs);
  // In real time the same imu is answered at once.
  EstimatorPipeline rt;
  Collect rt_sink;
  rt.on_imu(imu_at(0, 1, 1), rt_sink);
  EXPECT_EQ(rt_sink.states.size(), 1u);
}

// The flying HAL stands still for 90 ms (a deschedule; hal-sim then catches up 50 steps at once)
// while a second one goes on at 1 kHz: a run of 90 of the second's imu, but not a quarter of a
// second wide. It is refused, and the filter flies on when the first comes back.
TEST(EstimatorPipeline, ASecondHalsBurstWhileTheFirstStallsIsNoTakeover) {
  Fed f(100);
  ASSERT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  const std::uint32_t resets = f.sink.states.back().reset_count;
  for (std::uint64_t k = 1; k <= 90; ++k) {
    f.est.on_imu(imu_at(k * kMs, k, 0, kClock + 1), f.sink);
  }
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  EXPECT_EQ(f.est.counters().imu_other_clock, 90u);
  f.more(190, 50);
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  EXPECT_EQ(f.sink.states.back().reset_count, resets) << "not started over";
}

// A HAL stopped in lockstep with an imu still held (its pose never came: the writer went first).
// Every imu of the new HAL is answered, its repeats too, whatever the old clock holds: held, the
// new HAL's unanswered first step, said again and again, would never have stepped. What the old
// clock holds is answered at the takeover, before the takeover's own imu.
TEST(EstimatorPipelineLockstep, ANewHalIsAnsweredWhateverTheOldOneLeftHeld) {
  Fed f(40, /*lockstep=*/true);
  f.est.on_imu(imu_at(40 * kMs, ++f.imu_seq, f.pose_seq + 1), f.sink);
  ASSERT_EQ(f.sink.states.size(), 40u) << "held for its pose";
  const msg::Imu first = imu_at(kMs, 1, 1, kClock + 1);
  f.est.on_imu(first, f.sink);
  ASSERT_EQ(f.sink.states.size(), 41u);
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock + 1);
  f.est.on_imu(first, f.sink);  // said again
  ASSERT_EQ(f.sink.states.size(), 42u) << "a repeat is answered again";
  EXPECT_EQ(f.sink.states.back().hdr.stamp_ns, first.hdr.stamp_ns);
  const std::uint64_t needed = takeover_imu();
  for (std::uint64_t k = 2; k <= needed; ++k) {
    f.est.on_imu(imu_at(k * kMs, k, 0, kClock + 1), f.sink);
  }
  EXPECT_EQ(f.est.counters().clock_changes, 1u);
  ASSERT_EQ(f.sink.states.size(), 42u + needed);
  EXPECT_EQ(f.sink.states[f.sink.states.size() - 2].hdr.clock_id, kClock) << "the held one";
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock + 1);
}

// A HAL swapped in lockstep: every imu of it is answered (rule 1), those before it is followed as
// uninitialised states on its own clock, none held for its pose. Its first pose may overtake its
// first imu: the pose waits for the imu that moves the pipeline to its clock, and that imu, which
// names it, is answered at once.
TEST(EstimatorPipelineLockstep, ANewHalIsAnsweredAtEveryImuAndFollowedOnceItsImuComeAlone) {
  Fed f(40, /*lockstep=*/true);
  ASSERT_EQ(f.sink.states.size(), 40u);
  const std::uint64_t needed = takeover_imu();
  f.est.on_mocap(pose_at(needed * kMs, 1, 0.0, kClock + 1), f.sink);
  for (std::uint64_t k = 1; k < needed; ++k) {
    f.est.on_imu(imu_at(k * kMs, k, /*mocap_seq=*/1, kClock + 1), f.sink);
    ASSERT_EQ(f.sink.states.size(), 40u + k) << "answered at once, not held";
    EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock + 1);
    EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_UNINITIALISED);
    EXPECT_EQ(f.sink.states.back().position_ned_m[0], 0.0);
  }
  EXPECT_EQ(f.est.counters().clock_changes, 0u);
  f.est.on_imu(imu_at(needed * kMs, needed, 1, kClock + 1), f.sink);
  ASSERT_EQ(f.sink.states.size(), 40u + needed) << "not held for a pose that already came";
  EXPECT_EQ(f.sink.states.back().hdr.clock_id, kClock + 1);
  EXPECT_EQ(f.est.counters().clock_changes, 1u);
  EXPECT_EQ(f.est.counters().mocap_rejected, 0u);
  f.imu_seq = needed;
  f.pose_seq = 1;
  f.more(needed + 1, 100, kClock + 1);
  EXPECT_EQ(f.sink.states.size(), 140u + needed);
  EXPECT_EQ(f.sink.states.back().status, msg::ESTIMATE_OK);
  EXPECT_EQ(f.est.counters().hold_overflows, 0u);
}

// A lockstep HAL says its first step again until the graph answers it: whatever of it got
// through the first time is answered again, byte for byte, and nothing counts as rejected.
TEST(EstimatorPipelineLockstep, ARepeatedSampleIsAnsweredAgainNotRejected) {
  Fed f(40, /*lockstep=*/true);
  const std::size_t answered = f.sink.states.size();
  ASSERT_EQ(answered, 40u);
  const msg::MocapPose pose = pose_at(40 * kMs, ++f.pose_seq);
  const msg::Imu imu = imu_at(40 * kMs, ++f.imu_seq, f.pose_seq);
  f.est.on_imu(imu, f.sink);
  f.est.on_imu(imu, f.sink);  // said again while it still waits for its pose
  EXPECT_EQ(f.sink.states.size(), answered) << "held: answered once its pose comes";
  f.est.on_mocap(pose, f.sink);
  ASSERT_EQ(f.sink.states.size(), answered + 1);
  f.est.on_mocap(pose, f.sink);
  f.est.on_imu(imu, f.sink);
  ASSERT_EQ(f.sink.states.size(), answered + 2);
  EXPECT_EQ(std::memcmp(&f.sink.states[answered], &f.sink.states[answered + 1],
                        sizeof(msg::VehicleState)),
            0);
  EXPECT_EQ(f.est.counters().repeats, 3u);
  EXPECT_EQ(f.est.rejected_total(), 0u);
  EXPECT_TRUE(f.sink.rejections.empty()) << f.sink.rejections.front();
  // The same stamp under a new seq is not a repeat: a writer that did not advance its clock.
  msg::Imu stuck = imu;
  ++stuck.hdr.seq;
  f.est.on_imu(stuck, f.sink);
  EXPECT_EQ(f.est.counters().imu_rejected, 1u);
}

// One sample of a lockstep stream, in the order a run delivers it.
struct Event {
  bool is_pose;
  msg::Imu imu;
  msg::MocapPose pose;
};

// A lockstep pipeline's answers to `events`, and its refusals.
std::vector<msg::VehicleState> run_lockstep(const std::vector<Event>& events,
                                            std::vector<std::string>* rejections = nullptr) {
  EstimatorPipeline est({}, true);
  Collect sink;
  for (const Event& e : events) {
    if (e.is_pose) {
      est.on_mocap(e.pose, sink);
    } else {
      est.on_imu(e.imu, sink);
    }
  }
  if (rejections != nullptr) *rejections = sink.rejections;
  return sink.states;
}

void expect_same_bits(const std::vector<msg::VehicleState>& a,
                      const std::vector<msg::VehicleState>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(0, std::memcmp(&a[i], &b[i], sizeof(msg::VehicleState))) << "state " << i;
  }
}

TEST(EstimatorPipelineLockstep, ArrivalOrderDoesNotChangeOneBit) {
  // The same stream twice: once in publish order, once with every pose arriving late (after
  // the imu that names it, and after the next pose's imu too). Lockstep pairing must make
  // both runs produce identical bytes.
  std::vector<Event> ordered;
  std::uint64_t pose_seq = 0;
  for (std::uint64_t k = 0; k < 400; ++k) {
    if (k % 8 == 3) {
      // 5 ms latency: stamped in the past, published now.
      const std::uint64_t stamp = k >= 5 ? (k - 5) * kMs : 0;
      ++pose_seq;
      msg::MocapPose p =
          pose_at(stamp + pose_seq * 10, pose_seq, 0.001 * std::sin(0.1 * static_cast<double>(k)));
      ordered.push_back({true, {}, p});
    }
    msg::Imu imu = imu_at(k * kMs, k + 1, pose_seq);
    imu.accel_frd_m_s2[0] = 0.05 * std::cos(0.05 * static_cast<double>(k));
    ordered.push_back({false, imu, {}});
  }
  std::vector<Event> shuffled;
  std::vector<Event> late;
  for (const Event& e : ordered) {
    if (e.is_pose) {
      late.push_back(e);
      if (late.size() > 2) {
        shuffled.push_back(late.front());
        late.erase(late.begin());
      }
    } else {
      shuffled.push_back(e);
    }
  }
  for (const Event& e : late) shuffled.push_back(e);

  const auto a = run_lockstep(ordered);
  ASSERT_EQ(a.size(), 400u);
  EXPECT_EQ(a.back().status, msg::ESTIMATE_OK);
  expect_same_bits(a, run_lockstep(shuffled));
}

// A new HAL's poses may overtake its first imus: however many arrive before the first imu, the
// result is the one of publish order, to the bit.
TEST(EstimatorPipelineLockstep, PosesOvertakingTheFirstImuChangeNotOneBit) {
  std::vector<Event> ordered;
  std::uint64_t pose_seq = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    if (k % 8 == 0) {
      ++pose_seq;
      ordered.push_back({true, {}, pose_at(k * kMs, pose_seq, 0.0005 * static_cast<double>(k))});
    }
    ordered.push_back({false, imu_at(k * kMs, k + 1, pose_seq), {}});
  }
  // The first four poses, all published before imu 25, arrive before imu 0.
  std::vector<Event> overtaken;
  for (const Event& e : ordered)
    if (e.is_pose && e.pose.hdr.seq <= 4) overtaken.push_back(e);
  for (const Event& e : ordered)
    if (!e.is_pose || e.pose.hdr.seq > 4) overtaken.push_back(e);

  std::vector<std::string> ra, rb;
  const auto a = run_lockstep(ordered, &ra);
  const auto b = run_lockstep(overtaken, &rb);
  EXPECT_TRUE(ra.empty());
  EXPECT_TRUE(rb.empty()) << rb.front();
  ASSERT_EQ(a.size(), 200u);
  EXPECT_EQ(a.back().status, msg::ESTIMATE_OK);
  expect_same_bits(a, b);
}

TEST(EstimatorPipelineLockstep, FusesOnlyThePosesUpToTheImusSeq) {
  PipelineConfig cfg;
  cfg.filter.init_poses = 1;
  EstimatorPipeline est(cfg, true);
  Collect sink;
  est.on_mocap(pose_at(0, 1), sink);
  est.on_imu(imu_at(kMs, 1, 1), sink);  // initialises on pose 1
  ASSERT_TRUE(est.filter().initialised());
  est.on_mocap(pose_at(kMs + kMs / 2, 2), sink);
  est.on_mocap(pose_at(kMs + kMs * 8 / 10, 3), sink);  // arrived early: belongs to a later imu
  est.on_imu(imu_at(2 * kMs, 2, 2), sink);
  ASSERT_EQ(sink.states.size(), 2u);
  EXPECT_EQ(est.filter().counters().fused, 1u);
  EXPECT_EQ(est.filter().pending_size(), 1u);
  est.on_imu(imu_at(3 * kMs, 3, 3), sink);
  EXPECT_EQ(est.filter().pending_size(), 0u);
  EXPECT_EQ(est.filter().counters().fused, 2u);
}

}  // namespace
}  // namespace omni::estimator
