// ROS 2 (ENU/FLU, CLOCK_REALTIME stamps) to the estimator's NED/FRD pose on CLOCK_MONOTONIC.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "omni/estimator/input_checks.hpp"
#include "omni/estimator/ros2_pose.hpp"

namespace omni::estimator {
namespace {

TEST(Ros2Pose, AKnownEnuFluPoseBecomesTheExpectedNedFrdPose) {
  // FLU aligned with ENU: the body's nose points east.
  const Ros2Pose a =
      enu_flu_to_ned_frd(Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Quaterniond::Identity());
  EXPECT_LT((a.position_ned_m - Eigen::Vector3d(2.0, 1.0, -3.0)).norm(), 1e-12);
  const Eigen::Quaterniond east(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(a.attitude.angularDistance(east), 1e-12);
  // Nose north (ENU yaw +90° about up) and rolled 10° to the left (negative about FLU x): a
  // turn about the shared forward axis keeps its sign in FRD.
  const Eigen::Quaterniond q_enu =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(-10.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX());
  const Ros2Pose b = enu_flu_to_ned_frd(Eigen::Vector3d::Zero(), q_enu);
  const Eigen::Quaterniond expected(
      Eigen::AngleAxisd(-10.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX()));
  EXPECT_LT(b.attitude.angularDistance(expected), 1e-12);
  EXPECT_GE(b.attitude.w(), 0.0);
  // The body's FRD down axis is the world's down when level.
  EXPECT_LT((a.attitude * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

// A zero quaternion (some drivers' "not tracked") or a scaled one must reach the pipeline's check
// as it came, not made unit by the frame change: Eigen normalises a zero quaternion to zero, whose
// rotation matrix is the identity, a level attitude from nothing.
TEST(Ros2Pose, ANonUnitQuaternionStaysNonUnitAndIsRefused) {
  const auto checked = [](const Eigen::Quaterniond& q_enu) {
    Ros2PoseIntake intake(200'000'000);
    const msg::MocapPose pose =
        intake.pose(Eigen::Vector3d(1.0, 2.0, 0.5), q_enu, 0, 0, {1'000'000'000, 5'000'000}, 7);
    return check_mocap(pose, InputLimits{});
  };
  EXPECT_EQ(checked(Eigen::Quaterniond::Identity()), nullptr);
  EXPECT_EQ(checked(Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0)),
            std::string("attitude not normalised"));
  EXPECT_EQ(checked(Eigen::Quaterniond(2.0, 0.0, 0.0, 0.0)),
            std::string("attitude not normalised"));
  const double nan = std::nan("");
  EXPECT_NE(checked(Eigen::Quaterniond(nan, 0.0, 0.0, 0.0)), nullptr);
}

TEST(Ros2Pose, StampsMoveFromTheRealtimeToTheMonotonicClock) {
  constexpr std::uint64_t kRt = 1'700'000'000'000'000'000ull;
  constexpr std::uint64_t kMono = 50'000'000'000ull;
  bool fallback = true;
  // 3 ms old on the ROS clock -> 3 ms before now on the monotonic one.
  const std::uint64_t s =
      ros_stamp_to_monotonic_ns(1'700'000'000, 0, kRt + 3'000'000, kMono, 200'000'000, &fallback);
  EXPECT_EQ(s, kMono - 3'000'000);
  EXPECT_FALSE(fallback);
  // A zero stamp, a future one and a stale one fall back to the arrival time.
  EXPECT_EQ(ros_stamp_to_monotonic_ns(0, 0, kRt, kMono, 200'000'000, &fallback), kMono);
  EXPECT_TRUE(fallback);
  EXPECT_EQ(ros_stamp_to_monotonic_ns(1'700'000'001, 0, kRt, kMono, 200'000'000), kMono);
  EXPECT_EQ(ros_stamp_to_monotonic_ns(1'699'999'999, 0, kRt, kMono, 200'000'000), kMono);
  EXPECT_EQ(ros_stamp_to_monotonic_ns(1'700'000'000, 2'000'000'000u, kRt, kMono, 200'000'000),
            kMono);
}

// What the estimator's ros2 source sends on, message by message: numbered, sourced, stamped on
// the monotonic clock and in NED/FRD.
TEST(Ros2Pose, TheIntakeNumbersStampsAndConvertsEachMessage) {
  constexpr std::uint64_t kRt = 1'700'000'000'000'000'000ull;
  constexpr std::uint64_t kMono = 50'000'000'000ull;
  Ros2PoseIntake intake(200'000'000);
  bool fallback = true;
  const msg::MocapPose first =
      intake.pose(Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Quaterniond::Identity(), 1'700'000'000, 0,
                  {kRt + 4'000'000, kMono}, 42, &fallback);
  EXPECT_FALSE(fallback);
  EXPECT_EQ(first.hdr.stamp_ns, kMono - 4'000'000);
  EXPECT_EQ(first.hdr.origin_ns, first.hdr.stamp_ns);
  EXPECT_EQ(first.hdr.seq, 1u);
  EXPECT_EQ(first.hdr.clock_id, 42u);
  EXPECT_EQ(first.source, msg::MOCAP_SOURCE_ROS2);
  EXPECT_TRUE(first.tracking_valid);
  EXPECT_DOUBLE_EQ(first.position_ned_m[0], 2.0);
  EXPECT_DOUBLE_EQ(first.position_ned_m[1], 1.0);
  EXPECT_DOUBLE_EQ(first.position_ned_m[2], -3.0);
  // Nose east: 90° about down.
  EXPECT_NEAR(first.attitude_wxyz[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(first.attitude_wxyz[3], std::sqrt(0.5), 1e-12);
  EXPECT_EQ(check_mocap(first, InputLimits{}), nullptr);
  // A driver stamping 0 gets its arrival time, and the count goes on.
  const msg::MocapPose second =
      intake.pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), 0, 0,
                  {kRt + 5'000'000, kMono + 1'000'000}, 42, &fallback);
  EXPECT_TRUE(fallback);
  EXPECT_EQ(second.hdr.stamp_ns, kMono + 1'000'000);
  EXPECT_EQ(second.hdr.seq, 2u);
}

}  // namespace
}  // namespace omni::estimator
