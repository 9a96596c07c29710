// The rotor and servo mapping onto PX4's direct-actuator outputs: each rotor
// and servo round-trips, NaN (stopped) while disarmed, ranges clamped, trim
// and direction from the vehicle file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "omni/hal_px4/actuator_mapping.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::hal_px4 {
namespace {

model::VehicleSpec x500() {
  return model::load_vehicle_file(std::filesystem::path(OMNI_SOURCE_DIR) /
                                  "deploy/vehicles/x500-gimbal.yaml");
}

msg::ActuatorCommand command_for(const model::VehicleSpec& v, bool armed) {
  msg::ActuatorCommand c{};
  c.rotor_count = static_cast<std::uint8_t>(v.rotors.size());
  c.armed = armed;
  for (std::size_t i = 0; i < v.rotors.size(); ++i) {
    c.thrust_n[i] = 2.0 + 2.5 * static_cast<double>(i);
    c.tilt_rad[i] = -0.5 + 0.3 * static_cast<double>(i);
  }
  return c;
}

TEST(ActuatorMapping, EveryRotorAndServoRoundTrips) {
  const auto v = x500();
  const ActuatorMapping map(v);
  const auto cmd = command_for(v, true);
  px4_msgs::msg::dds_::ActuatorMotors_ m{};
  px4_msgs::msg::dds_::ActuatorServos_ s{};
  for (double scale : {1.0, 1.2}) {
    map.map(cmd, true, scale, m, s);
    for (std::size_t i = 0; i < v.rotors.size(); ++i) {
      const float mc = m.control[v.rotors[i].motor_output];
      const float sc = s.control[v.rotors[i].servo_output];
      ASSERT_TRUE(std::isfinite(mc)) << "rotor " << i;
      EXPECT_GE(mc, 0.f);
      EXPECT_LE(mc, 1.f);
      EXPECT_GE(sc, -1.f);
      EXPECT_LE(sc, 1.f);
      EXPECT_NEAR(map.thrust_from_motor_control(i, mc, scale), cmd.thrust_n[i], 1e-5) << i;
      EXPECT_NEAR(map.tilt_from_servo_control(i, sc), cmd.tilt_rad[i], 1e-6) << i;
    }
  }
  // Compensation raises the control by the battery's scale.
  map.map(cmd, true, 1.0, m, s);
  const float at1 = m.control[v.rotors[0].motor_output];
  map.map(cmd, true, 1.2, m, s);
  EXPECT_NEAR(m.control[v.rotors[0].motor_output], at1 * 1.2f, 1e-6);
  // Unused outputs stay stopped.
  for (int k = static_cast<int>(v.rotors.size()); k < 12; ++k)
    EXPECT_TRUE(std::isnan(m.control[k]));
}

TEST(ActuatorMapping, NanWhenDisarmedEitherSide) {
  const auto v = x500();
  const ActuatorMapping map(v);
  px4_msgs::msg::dds_::ActuatorMotors_ m{};
  px4_msgs::msg::dds_::ActuatorServos_ s{};
  map.map(command_for(v, true), false, 1.0, m, s);
  for (float c : m.control) EXPECT_TRUE(std::isnan(c));
  map.map(command_for(v, false), true, 1.0, m, s);
  for (float c : m.control) EXPECT_TRUE(std::isnan(c));
  // Servos sit at neutral (tilt 0 plus trim), not at NaN, for the used outputs.
  for (std::size_t i = 0; i < v.rotors.size(); ++i) {
    EXPECT_NEAR(map.tilt_from_servo_control(i, s.control[v.rotors[i].servo_output]), 0.0, 1e-6);
  }
}

TEST(ActuatorMapping, RangesAreClamped) {
  const auto v = x500();
  const ActuatorMapping map(v);
  EXPECT_EQ(map.motor_control(0, 1e6, 1.0), 1.f);
  EXPECT_EQ(map.motor_control(0, v.rotors[0].thrust_max_n, 1.5), 1.f);
  EXPECT_NEAR(map.motor_control(0, -5.0, 1.0), v.rotors[0].thrust_min_n / v.rotors[0].thrust_max_n,
              1e-6);
  EXPECT_TRUE(std::isnan(map.motor_control(0, std::nan(""), 1.0)));
  EXPECT_GE(map.servo_control(0, 10.0), -1.f);
  EXPECT_LE(map.servo_control(0, 10.0), 1.f);
  EXPECT_NEAR(map.tilt_from_servo_control(0, map.servo_control(0, 10.0)), v.rotors[0].tilt_max_rad,
              1e-6);
  // PX4 sends -1 when it does not know the scale; an absurd one is ignored too.
  EXPECT_EQ(ActuatorMapping::usable_battery_scale(-1.0), 1.0);
  EXPECT_EQ(ActuatorMapping::usable_battery_scale(7.0), 1.0);
  EXPECT_EQ(ActuatorMapping::usable_battery_scale(1.1), 1.1);
}

// An asymmetric range: the half range is the larger side, and a tilt within it but past the
// smaller side is no tilt the servo is to be tested at.
TEST(ActuatorMapping, ATiltPastTheVehicleFilesRangeIsNotWithinIt) {
  auto v = x500();
  v.rotors[0].tilt_min_rad = -0.5;
  v.rotors[0].tilt_max_rad = 0.7;
  const ActuatorMapping map(v);
  EXPECT_NEAR(map.servo_half_range_rad(0), 0.7, 1e-12);
  EXPECT_TRUE(map.tilt_within_range(0, 0.7));
  EXPECT_TRUE(map.tilt_within_range(0, -0.5));
  EXPECT_FALSE(map.tilt_within_range(0, -0.6));
  EXPECT_FALSE(map.tilt_within_range(0, 0.71));
  EXPECT_FALSE(map.tilt_within_range(0, std::nan("")));
}

TEST(ActuatorMapping, TrimAndDirectionFromTheVehicleFile) {
  auto v = x500();
  v.rotors[1].servo_trim_rad = 0.1;
  v.rotors[1].servo_direction = -1;
  const ActuatorMapping map(v);
  const double half = map.servo_half_range_rad(1);
  EXPECT_NEAR(map.servo_control(1, 0.2), -(0.2 + 0.1) / half, 1e-6);
  EXPECT_NEAR(map.tilt_from_servo_control(1, map.servo_control(1, 0.2)), 0.2, 1e-6);
  // Rotor 0 is untouched: direction +1, no trim.
  EXPECT_NEAR(map.servo_control(0, 0.2), 0.2 / map.servo_half_range_rad(0), 1e-6);
}

TEST(Px4ThrustModel, SignalInvertsThrMdlFac) {
  for (double f : {0.0, 0.3, 0.7, 1.0}) {
    for (double t : {0.0, 0.1, 0.5, 0.9, 1.0}) {
      EXPECT_NEAR(thrust_fraction_from_signal(px4_motor_signal(t, f), f), t, 1e-9) << f << " " << t;
    }
  }
  // With f = 1 the signal is the square root of the thrust, as the vehicle file says.
  EXPECT_NEAR(px4_motor_signal(0.25, 1.0), 0.5, 1e-12);
}

}  // namespace
}  // namespace omni::hal_px4
