// omni-estimator as a process on real DDS: imu and mocap_pose in, one vehicle_state per imu
// out (with its origin), estimator_status at its cadence, in the lockstep profile where the
// estimator pairs each imu with the pose it names.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <optional>
#include <thread>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/foreign/ros2_msgs.hpp"
#include "omni/msg/stamp_rules.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "process.hpp"
#include "stand_in_node.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;
constexpr std::uint32_t kClock = 42;
constexpr std::uint64_t kMs = 1'000'000;

class EstimatorProcess : public ::testing::TestWithParam<const char*> {};

TEST_P(EstimatorProcess, AnswersEveryImuAndInitialisesFromMocapPoses) {
  Process est(lockstep_service(OMNI_BIN_ESTIMATOR, GetParam()));
  bus::Node node("estimator-test", stand_in_options(GetParam()));
  auto imu_pub = node.publish(bus::topics::imu);
  auto pose_pub = node.publish(bus::topics::mocap_pose);
  std::vector<msg::VehicleState> states;
  std::vector<msg::EstimatorStatus> statuses;
  // An answer to a step said again is the first answer again, kept once.
  const bus::Subscription state_sub =
      node.subscribe(bus::topics::vehicle_state, [&](const msg::VehicleState& s) {
        if (states.empty() || !msg::same_sample(s.hdr, states.back().hdr)) states.push_back(s);
      });
  const bus::Subscription status_sub = node.subscribe(
      bus::topics::estimator_status, [&](const msg::EstimatorStatus& s) { statuses.push_back(s); });
  // Our writers matched, so nothing written from here on is lost to discovery.
  ASSERT_TRUE(spin_until(
      [&] {
        return imu_pub.matched() > 0 && pose_pub.matched() > 0 && state_sub.matched() > 0 &&
               status_sub.matched() > 0;
      },
      20s, node))
      << est.output();

  constexpr std::uint64_t kSteps = 300;
  std::uint64_t pose_seq = 0;
  for (std::uint64_t k = 0; k < kSteps; ++k) {
    const std::uint64_t t = k * kMs;
    std::optional<msg::MocapPose> pose;
    if (k % 8 == 0) {
      pose.emplace();
      pose->hdr = {t, t, ++pose_seq, kClock};
      pose->position_ned_m = {1.0, -2.0, -0.5};
      pose->attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
      pose->tracking_valid = true;
      pose->mean_error_m = 0.0005;
    }
    msg::Imu imu{};
    imu.hdr = {t, t + 1, k + 1, kClock};
    imu.accel_frd_m_s2 = {0.0, 0.0, -9.80665};
    imu.mocap_seq = pose_seq;
    // Paced as hal-sim paces lockstep: the next step only once this one is answered, and the
    // step said again every 10 ms until then (the estimator reads imu best effort).
    bool answered = false;
    for (int said = 0; said < 1000 && !answered; ++said) {
      if (pose) {
        ASSERT_TRUE(pose_pub.write(*pose));
      }
      ASSERT_TRUE(imu_pub.write(imu));
      answered = spin_until([&] { return states.size() > k; }, 10ms, node);
    }
    ASSERT_TRUE(answered) << "no answer to imu " << k << "\n" << est.output();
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

// A ROS 2 mocap driver without ROS: a plain DDS writer with ROS 2's type name
// (geometry_msgs::msg::dds_::PoseStamped_) on rt/<topic>, publishing ENU/FLU with
// CLOCK_REALTIME stamps, as vrpn_mocap does. The estimator must take it in and report the pose
// in NED.
TEST_P(EstimatorProcess, ARos2PoseStampedWriterReachesTheEstimatorInNed) {
  Process est({OMNI_BIN_ESTIMATOR, "--domain", std::to_string(test_domain()), "--dds", GetParam(),
               "--mocap-source", "ros2", "--ros2-topic", "/vrpn_mocap/quad/pose"});
  bus::Node node("ros2-driver", test_node_options(GetParam()));
  const auto topic =
      bus::ros2_topic<geometry_msgs::msg::dds_::PoseStamped_>("/vrpn_mocap/quad/pose");
  ASSERT_EQ(topic.name, "rt/vrpn_mocap/quad/pose");
  auto pose_pub = node.publish(topic);
  auto imu_pub = node.publish(bus::topics::imu);
  msg::VehicleState last{};
  std::size_t states = 0;
  const bus::Subscription state_sub =
      node.subscribe(bus::topics::vehicle_state, [&](const msg::VehicleState& s) {
        last = s;
        ++states;
      });
  ASSERT_TRUE(spin_until(
      [&] { return pose_pub.matched() > 0 && imu_pub.matched() > 0 && state_sub.matched() > 0; },
      20s, node))
      << est.output();
  // Real time: imu at ~1 kHz stamped on CLOCK_MONOTONIC, poses at ~125 Hz on CLOCK_REALTIME.
  // The loop ends as soon as the estimate is good; the long limit is for a loaded machine.
  const auto until = std::chrono::steady_clock::now() + 20s;
  std::uint64_t k = 0;
  while (std::chrono::steady_clock::now() < until &&
         !(states > 200 && last.status == msg::ESTIMATE_OK)) {
    if (k % 8 == 0) {
      geometry_msgs::msg::dds_::PoseStamped_ m{};
      timespec rt{};
      clock_gettime(CLOCK_REALTIME, &rt);
      m.header.stamp.sec = static_cast<std::int32_t>(rt.tv_sec);
      m.header.stamp.nanosec = static_cast<std::uint32_t>(rt.tv_nsec);
      m.pose.position = {1.0, 2.0, 3.0};          // ENU
      m.pose.orientation = {0.0, 0.0, 0.0, 1.0};  // x, y, z, w: nose east
      pose_pub.write(m);
    }
    msg::Imu imu{};
    const std::uint64_t t = runtime::monotonic_ns();
    imu.hdr = {t, t, ++k, 5};
    imu.accel_frd_m_s2 = {0.0, 0.0, -9.80665};
    imu_pub.write(imu);
    node.spin_once(1ms);
  }
  ASSERT_EQ(last.status, msg::ESTIMATE_OK) << states << " states\n" << est.output();
  EXPECT_NEAR(last.position_ned_m[0], 2.0, 0.01);
  EXPECT_NEAR(last.position_ned_m[1], 1.0, 0.01);
  EXPECT_NEAR(last.position_ned_m[2], -3.0, 0.01);
  // Nose east: yaw +90° about down.
  EXPECT_NEAR(last.attitude_wxyz[0], std::sqrt(0.5), 0.01);
  EXPECT_NEAR(last.attitude_wxyz[3], std::sqrt(0.5), 0.01);

  // A driver whose clock is not this machine's: the pose is taken at its arrival, and said so.
  geometry_msgs::msg::dds_::PoseStamped_ unsynced{};
  unsynced.header.stamp.sec = 1;
  unsynced.pose.position = {1.0, 2.0, 3.0};
  unsynced.pose.orientation = {0.0, 0.0, 0.0, 1.0};
  const bool told = spin_until(
      [&] {
        pose_pub.write(unsynced);
        return est.output().find("its arrival time is taken") != std::string::npos;
      },
      10s, node);
  EXPECT_TRUE(told) << est.output();
}

// A NatNet datagram that does not decode is bad input like any other: counted in health (and
// logged at a limited rate), and the estimator goes on.
TEST_P(EstimatorProcess, AMalformedNatNetDatagramIsCountedInHealth) {
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(tx, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  {  // A free port, for the estimator to bind a moment later.
    ASSERT_EQ(::bind(tx, reinterpret_cast<sockaddr*>(&to), sizeof to), 0);
    socklen_t len = sizeof to;
    ::getsockname(tx, reinterpret_cast<sockaddr*>(&to), &len);
    ::close(tx);
  }
  const int sender = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(sender, 0);
  Process est({OMNI_BIN_ESTIMATOR, "--domain", std::to_string(test_domain()), "--dds", GetParam(),
               "--mocap-source", "natnet", "--natnet-multicast", "", "--natnet-interface",
               "127.0.0.1", "--natnet-data-port", std::to_string(ntohs(to.sin_port)),
               "--natnet-rigid-body-id", "1", "--natnet-clock-hz", "1000000"});
  bus::Node node("natnet-sender", test_node_options(GetParam()));
  std::optional<msg::Health> health;
  const bus::Subscription health_sub =
      node.subscribe(bus::topics::health, [&](const msg::Health& h) {
        if (h.service.view() == "estimator") health = h;
      });
  ASSERT_TRUE(spin_until([&] { return health.has_value(); }, 20s, node)) << est.output();
  EXPECT_EQ(health->rejected_inputs, 0u);
  // A frame (message id 7) whose header claims more bytes than came.
  const std::uint8_t bad[] = {7, 0, 0xff, 0x00, 1, 2};
  auto next = std::chrono::steady_clock::now();
  const bool counted = spin_until(
      [&] {
        if (std::chrono::steady_clock::now() >= next) {
          ::sendto(sender, bad, sizeof bad, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
          next += 50ms;
        }
        return health->rejected_inputs > 0;
      },
      20s, node);
  ::close(sender);
  ASSERT_TRUE(counted) << est.output();
  EXPECT_NE(est.output().find("natnet: "), std::string::npos) << est.output();
  est.signal(SIGTERM);
  const auto rc = est.wait(20s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << est.output();
}

INSTANTIATE_TEST_SUITE_P(Backends, EstimatorProcess, ::testing::Values("fastdds", "cyclonedds"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace omni::test
