// Per-sample checks of PX4's data and the connect-time 1.16 plausibility verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni/hal_px4/px4_input_checks.hpp"
#include "omni/hal_px4/px4_plausibility.hpp"

namespace omni::hal_px4 {
namespace {

namespace Status = px4_msgs::msg::VehicleStatus_Constants;

px4_msgs::msg::dds_::SensorCombined_ resting(std::uint64_t t_us) {
  px4_msgs::msg::dds_::SensorCombined_ s{};
  s.timestamp = t_us;
  s.gyro_rad = {0.01f, 0.f, -0.01f};
  s.accelerometer_m_s2 = {0.f, 0.f, -9.81f};
  s.gyro_integral_dt = 5000;
  s.accelerometer_integral_dt = 5000;
  return s;
}

px4_msgs::msg::dds_::VehicleStatus_ status(std::uint64_t t_us) {
  px4_msgs::msg::dds_::VehicleStatus_ s{};
  s.timestamp = t_us;
  s.arming_state = Status::ARMING_STATE_DISARMED;
  s.nav_state = Status::NAVIGATION_STATE_POSCTL;
  s.vehicle_type = Status::VEHICLE_TYPE_ROTARY_WING;
  return s;
}

TEST(Px4InputChecks, SensorCombinedRejectsBadSamples) {
  msg::StampOrder order(false);
  order.take(1000 * 1000);  // a sample at 1000 us taken
  EXPECT_FALSE(check_sensor_combined(resting(2000), order));
  EXPECT_TRUE(check_sensor_combined(resting(1000), order)) << "stamp must advance";
  EXPECT_TRUE(check_sensor_combined(resting(0), order));
  EXPECT_TRUE(check_sensor_combined(resting(std::numeric_limits<std::uint64_t>::max()), order));
  auto s = resting(2000);
  s.gyro_rad[1] = std::nanf("");
  EXPECT_TRUE(check_sensor_combined(s, order));
  s = resting(2000);
  s.accelerometer_m_s2[2] = 1e4f;
  EXPECT_TRUE(check_sensor_combined(s, order));
}

// One corrupt timestamp from the far future is refused; taken, it would have made every later
// sample look old.
TEST(Px4InputChecks, ASensorCombinedFromTheFarFutureIsRefused) {
  msg::StampOrder order(false);
  order.take(1000 * 1000);
  const auto far = check_sensor_combined(resting(1000 + 60'000'000), order);
  ASSERT_TRUE(far.has_value());
  EXPECT_NE(far->find("jumped too far ahead of 1000"), std::string::npos) << *far;
  EXPECT_FALSE(check_sensor_combined(resting(6000), order));
}

// The pose forwarded to EKF2: a NaN residual would become a NaN position variance, and its
// quality an int8 cast of NaN.
TEST(Px4InputChecks, MocapPoseForwardedToPx4) {
  msg::MocapPose p{};
  p.position_ned_m = {1.0, -2.0, -1.5};
  p.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
  p.mean_error_m = 0.0005;
  p.tracking_valid = true;
  EXPECT_FALSE(check_mocap_pose(p));
  msg::MocapPose bad = p;
  bad.mean_error_m = std::nan("");
  EXPECT_TRUE(check_mocap_pose(bad));
  bad.mean_error_m = -0.001;
  EXPECT_TRUE(check_mocap_pose(bad));
  bad.mean_error_m = 1e39;  // a float variance of it would be infinite
  EXPECT_TRUE(check_mocap_pose(bad));
  bad.mean_error_m = 1.0;
  EXPECT_FALSE(check_mocap_pose(bad));
  bad = p;
  bad.attitude_wxyz = {0.0, 0.0, 0.0, 0.0};
  EXPECT_TRUE(check_mocap_pose(bad));
  bad = p;
  bad.position_ned_m[2] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(check_mocap_pose(bad));
  bad = p;
  bad.position_ned_m[0] = 5000.0;
  EXPECT_TRUE(check_mocap_pose(bad));
}

// A hall or a mocap source the estimator's config allows for (--estimator-config) is allowed for
// here too: EKF2 must not lose the poses the graph's estimator takes.
TEST(Px4InputChecks, MocapPoseTakesTheEstimatorsLimits) {
  msg::MocapPose p{};
  p.position_ned_m = {1500.0, 0.0, -1.0};
  p.attitude_wxyz = {1.004, 0.0, 0.0, 0.0};
  p.mean_error_m = 0.0005;
  EXPECT_EQ(check_mocap_pose(p).value_or(""), "mocap_pose attitude not normalised");
  const msg::MocapPoseLimits wide{2000.0, 0.01};
  EXPECT_FALSE(check_mocap_pose(p, wide));
  p.attitude_wxyz[0] = 1.0;
  EXPECT_EQ(check_mocap_pose(p).value_or(""), "mocap_pose position out of range");
  p.position_ned_m[0] = 2500.0;
  EXPECT_EQ(check_mocap_pose(p, wide).value_or(""), "mocap_pose position out of range");
}

TEST(Px4InputChecks, VehicleStatusAndTimesync) {
  EXPECT_FALSE(check_vehicle_status(status(1)));
  auto s = status(1);
  s.arming_state = 0;
  EXPECT_TRUE(check_vehicle_status(s));
  s = status(1);
  s.nav_state = Status::NAVIGATION_STATE_MAX;
  EXPECT_TRUE(check_vehicle_status(s));
  px4_msgs::msg::dds_::TimesyncStatus_ t{};
  t.round_trip_time = 500;
  EXPECT_FALSE(check_timesync(t));
  t.round_trip_time = 2'000'000;
  EXPECT_TRUE(check_timesync(t));
  // PX4's offset to the companion's realtime clock (decades since 1970), and a corrupt one that
  // would overflow 64 bits of nanoseconds.
  t.round_trip_time = 500;
  t.estimated_offset = 1'765'000'000'000'000;
  EXPECT_FALSE(check_timesync(t));
  t.estimated_offset = 9'000'000'000'000'000'000;
  EXPECT_TRUE(check_timesync(t));
  t.estimated_offset = -9'000'000'000'000'000'000;
  EXPECT_TRUE(check_timesync(t));
}

TEST(Px4Plausibility, A116StreamIsPlausible) {
  Px4Plausibility p;
  for (int i = 0; i < Px4Plausibility::kSensorSamples; ++i) {
    const std::uint64_t at_us = 1'000'000 + 5000 * static_cast<std::uint64_t>(i);
    p.on_sensor_combined(resting(at_us), at_us * 1000);
    EXPECT_NE(p.verdict(), Px4Plausibility::Verdict::kImplausible) << p.reason();
  }
  EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kPending) << "status still missing";
  p.on_vehicle_status(status(1'000'000), 1'000'000'000);
  p.on_vehicle_status(status(1'100'000), 1'100'000'000);
  EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kPlausible);
}

// PX4 rebooted while the first samples were judged (a parameter change from the ground station
// just as the HAL started): its clock starts again after a silence, which is no sign of another
// layout. The check starts over on the rebooted PX4's data; at once, the same stamps are garbage.
TEST(Px4Plausibility, APx4RebootWhileJudgedStartsTheCheckOver) {
  constexpr std::uint64_t kUptimeUs = 600'000'000;
  for (const bool silent : {true, false}) {
    Px4Plausibility p;
    std::uint64_t arrival_ns = 1'000'000'000;
    for (int i = 0; i < Px4Plausibility::kSensorSamples / 2; ++i, arrival_ns += 5'000'000) {
      p.on_sensor_combined(resting(kUptimeUs + 5000 * static_cast<std::uint64_t>(i)), arrival_ns);
    }
    p.on_vehicle_status(status(kUptimeUs), arrival_ns);
    if (silent) arrival_ns += Px4Plausibility::kRestartSilenceNs;
    // Booted 2 s ago: status and sensors both from the new clock.
    p.on_vehicle_status(status(2'000'000), arrival_ns);
    if (!silent) {
      EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kImplausible);
      continue;
    }
    for (int i = 0; i < Px4Plausibility::kSensorSamples; ++i, arrival_ns += 5'000'000) {
      EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kPending) << i << ": " << p.reason();
      p.on_sensor_combined(resting(2'000'000 + 5000 * static_cast<std::uint64_t>(i)), arrival_ns);
      EXPECT_NE(p.verdict(), Px4Plausibility::Verdict::kImplausible) << p.reason();
    }
    EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kPending)
        << "the rebooted PX4 has sent one status only";
    p.on_vehicle_status(status(2'500'000), arrival_ns);
    EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kPlausible) << p.reason();
    EXPECT_EQ(p.restarts(), 1);
  }
}

TEST(Px4Plausibility, ShiftedLayoutsAreRefusedNamingPx4_116) {
  {
    Px4Plausibility p;
    p.on_sensor_combined(resting(1'000'000), 1'000'000'000);
    p.on_sensor_combined(resting(900'000), 1'005'000'000);
    EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kImplausible);
    EXPECT_NE(p.reason().find("PX4 v1.16"), std::string::npos) << p.reason();
  }
  {
    Px4Plausibility p;
    auto s = status(1);
    s.arming_state = 77;
    p.on_vehicle_status(s, 1'000'000'000);
    EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kImplausible);
  }
  {
    Px4Plausibility p;
    px4_msgs::msg::dds_::VehicleOdometry_ o{};
    o.q = {0.5f, 0.5f, 0.5f, 0.9f};
    p.on_vehicle_odometry(o);
    EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kImplausible);
  }
  {
    Px4Plausibility p;
    auto s = resting(1'000'000);
    s.gyro_integral_dt = 0;
    p.on_sensor_combined(s, 1'000'000'000);
    EXPECT_EQ(p.verdict(), Px4Plausibility::Verdict::kImplausible);
  }
}

}  // namespace
}  // namespace omni::hal_px4
