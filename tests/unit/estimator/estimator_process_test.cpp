// omni-estimator as a process on real DDS: imu and mocap_pose in, one vehicle_state per imu
// out (with its origin), estimator_status at its cadence, in the lockstep profile where the
// estimator pairs each imu with the pose it names.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "process.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;
constexpr std::uint32_t kClock = 42;
constexpr std::uint64_t kMs = 1'000'000;

class EstimatorProcess : public ::testing::TestWithParam<const char*> {};

TEST_P(EstimatorProcess, AnswersEveryImuAndInitialisesFromMocapPoses) {
  Process est({OMNI_BIN_ESTIMATOR, "--domain", std::to_string(test_domain()), "--dds", GetParam(),
               "--qos-profile", "lockstep"});
  bus::NodeOptions opts;
  opts.domain = test_domain();
  opts.profile = bus::QosProfile::kLockstep;
  ASSERT_TRUE(bus::parse_backend(GetParam(), opts.backend));
  bus::Node node("estimator-test", opts);
  auto imu_pub = node.publish(bus::topics::imu);
  auto pose_pub = node.publish(bus::topics::mocap_pose);
  std::vector<msg::VehicleState> states;
  std::vector<msg::EstimatorStatus> statuses;
  const bus::Subscription state_sub = node.subscribe(
      bus::topics::vehicle_state, [&](const msg::VehicleState& s) { states.push_back(s); });
  const bus::Subscription status_sub = node.subscribe(
      bus::topics::estimator_status, [&](const msg::EstimatorStatus& s) { statuses.push_back(s); });
  // Both directions matched, so nothing written from here on is lost to discovery.
  ASSERT_TRUE(spin_until(
      [&] {
        return imu_pub.matched() > 0 && pose_pub.matched() > 0 && state_sub.matched() > 0 &&
               status_sub.matched() > 0;
      },
      20s, node))
      << est.output();
  // A reader's match is seen on both sides at slightly different times: give the other side
  // (the estimator's writer matching our reader) a moment before the first sample.
  spin_until([] { return false; }, 1500ms, node);

  constexpr std::uint64_t kSteps = 300;
  std::uint64_t pose_seq = 0;
  for (std::uint64_t k = 0; k < kSteps; ++k) {
    const std::uint64_t t = k * kMs;
    if (k % 8 == 0) {
      msg::MocapPose p{};
      p.hdr = {t, t, ++pose_seq, kClock};
      p.position_ned_m = {1.0, -2.0, -0.5};
      p.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
      p.tracking_valid = true;
      p.mean_error_m = 0.0005;
      ASSERT_TRUE(pose_pub.write(p));
    }
    msg::Imu imu{};
    imu.hdr = {t, t + 1, k + 1, kClock};
    imu.accel_frd_m_s2 = {0.0, 0.0, -9.80665};
    imu.mocap_seq = pose_seq;
    ASSERT_TRUE(imu_pub.write(imu));
    // Paced as hal-sim paces lockstep: the next step only once this one is answered.
    ASSERT_TRUE(spin_until([&] { return states.size() > k; }, 10s, node))
        << "no answer to imu " << k << "\n"
        << est.output();
  }
  ASSERT_TRUE(spin_until([&] { return states.size() >= kSteps; }, 30s, node))
      << states.size() << " states\n"
      << est.output();
  EXPECT_EQ(states.size(), kSteps);
  for (std::size_t i = 0; i < states.size(); ++i) {
    ASSERT_EQ(states[i].hdr.origin_ns, i * kMs + 1) << i;
    ASSERT_EQ(states[i].hdr.clock_id, kClock);
  }
  const msg::VehicleState& last = states.back();
  EXPECT_EQ(last.status, msg::ESTIMATE_OK);
  EXPECT_NEAR(last.position_ned_m[0], 1.0, 1e-3);
  EXPECT_NEAR(last.position_ned_m[1], -2.0, 1e-3);
  EXPECT_EQ(last.reset_count, 1u);
  EXPECT_GE(statuses.size(), 2u);
  EXPECT_LE(statuses.size(), 4u);
  est.signal(SIGTERM);
  const auto rc = est.wait(20s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << est.output();
}

INSTANTIATE_TEST_SUITE_P(Backends, EstimatorProcess, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace omni::test
