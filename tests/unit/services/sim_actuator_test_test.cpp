// omnictl actuator-test on the simulated HAL: one motor or one servo moves, props off, for the
// duration in sim time; the vehicle stays put; armed, airborne or bad requests are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "omni/hal_sim/sim_hal.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::hal_sim {
namespace {

msg::Command actuator_test(double rotor, double value, double kind, double duration_s) {
  msg::Command c;
  c.kind = msg::CMD_ACTUATOR_TEST;
  c.param[0] = rotor;
  c.param[1] = value;
  c.param[2] = kind;
  c.param[3] = duration_s;
  return c;
}

msg::Command plain(std::uint8_t kind) {
  msg::Command c;
  c.kind = kind;
  return c;
}

struct Bench {
  model::VehicleSpec vehicle =
      model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) + "/deploy/vehicles/x500-gimbal.yaml");
  SimHal hal{vehicle, SimHalOptions{}};
  std::string reason;

  std::uint8_t send(const msg::Command& c) { return hal.on_command(c, reason); }
  // Steps as a graph does, the pipeline answering each imu with a motors-safe command, so an
  // arm after it is not refused for want of one.
  void run_s(double s) {
    const int steps = static_cast<int>(std::lround(s / hal.core().dt_s()));
    for (int k = 0; k < steps; ++k) {
      const SimHal::Outputs& out = hal.sense();
      msg::ActuatorCommand safe{};
      safe.hdr = {hal.now_ns(), out.imu.hdr.stamp_ns, static_cast<std::uint64_t>(k) + 1,
                  hal.clock_id()};
      safe.rotor_count = static_cast<std::uint8_t>(vehicle.rotors.size());
      hal.on_actuator_command(safe);
      hal.advance();
    }
  }
  const model::ActuatorState& actuators() const { return hal.core().actuators(); }
};

TEST(SimActuatorTest, AMotorSpinsAloneWithThePropsOffAndStopsAfterItsDuration) {
  Bench b;
  ASSERT_EQ(b.send(actuator_test(2, 0.5, 0, 1.0)), msg::ACK_ACCEPTED) << b.reason;
  EXPECT_NE(b.reason.find("props off"), std::string::npos) << b.reason;
  b.run_s(0.5);
  EXPECT_NEAR(b.actuators().thrust_n[2], 0.5 * b.vehicle.rotors[2].thrust_max_n, 0.05);
  EXPECT_GT(b.actuators().speed_rad_s[2], 100.0);
  for (int i : {0, 1, 3}) EXPECT_EQ(b.actuators().thrust_n[i], 0.0) << "rotor " << i;
  // Half of thrust_max on one rotor would roll the vehicle over; without props it stays put.
  EXPECT_EQ(b.hal.core().state().position_ned_m, Eigen::Vector3d::Zero());
  EXPECT_TRUE(b.hal.core().ground().on_ground);
  EXPECT_FALSE(b.hal.status().armed);
  EXPECT_EQ(b.send(plain(msg::CMD_ARM)), msg::ACK_REJECTED) << "arming mid-test";
  b.run_s(0.8);  // the test's end, then the motor's 25 ms spin-down
  EXPECT_FALSE(b.hal.actuator_test_running());
  EXPECT_TRUE(b.hal.core().props_fitted());
  EXPECT_LT(b.actuators().thrust_n[2], 0.05) << "stopped after 1 s";
  EXPECT_EQ(b.send(plain(msg::CMD_ARM)), msg::ACK_ACCEPTED) << b.reason;
}

TEST(SimActuatorTest, AServoTurnsAloneAndNoMotorRuns) {
  Bench b;
  const double tilt = 15.0 * M_PI / 180.0;
  ASSERT_EQ(b.send(actuator_test(1, tilt, 1, 0.5)), msg::ACK_ACCEPTED) << b.reason;
  b.run_s(0.3);
  EXPECT_NEAR(b.actuators().tilt_rad[1], tilt, 1e-9);
  for (int i : {0, 2, 3}) EXPECT_EQ(b.actuators().tilt_rad[i], 0.0) << "servo " << i;
  EXPECT_EQ(b.actuators().thrust_n.maxCoeff(), 0.0);
  b.run_s(0.5);
  EXPECT_NEAR(b.actuators().tilt_rad[1], 0.0, 1e-9) << "back to neutral";
}

TEST(SimActuatorTest, RefusedArmedAndForRequestsOutsideTheVehicleFile) {
  Bench b;
  EXPECT_EQ(b.send(actuator_test(4, 0.5, 0, 1.0)), msg::ACK_REJECTED);
  EXPECT_NE(b.reason.find("no rotor 4"), std::string::npos) << b.reason;
  EXPECT_EQ(b.send(actuator_test(0, 1.5, 0, 1.0)), msg::ACK_REJECTED);
  EXPECT_EQ(b.send(actuator_test(0, NAN, 0, 1.0)), msg::ACK_REJECTED);
  EXPECT_EQ(b.send(actuator_test(0, 60.0 * M_PI / 180.0, 1, 1.0)), msg::ACK_REJECTED);
  EXPECT_NE(b.reason.find("servo range"), std::string::npos) << b.reason;
  EXPECT_EQ(b.send(actuator_test(0, 0.2, 2, 1.0)), msg::ACK_REJECTED);
  EXPECT_EQ(b.send(actuator_test(0, 0.2, 0, 11.0)), msg::ACK_REJECTED);
  EXPECT_EQ(b.send(actuator_test(0, 0.2, 0, 0.0)), msg::ACK_REJECTED);
  EXPECT_FALSE(b.hal.actuator_test_running());
  EXPECT_TRUE(b.hal.core().props_fitted());
  // Each asked for what cannot be: bad inputs, for the service to count.
  EXPECT_EQ(b.hal.bad_requests(), 7u);

  b.run_s(0.01);
  ASSERT_EQ(b.send(plain(msg::CMD_ARM)), msg::ACK_ACCEPTED) << b.reason;
  EXPECT_EQ(b.send(actuator_test(0, 0.2, 0, 1.0)), msg::ACK_REJECTED);
  EXPECT_NE(b.reason.find("armed"), std::string::npos) << b.reason;
  EXPECT_EQ(b.hal.bad_requests(), 7u) << "refused for the state, not for what it asked";
}

// The request checks both HALs share (hal-px4 calls the same function): each refusal names
// what is wrong, and a good request comes back as asked.
TEST(ActuatorTestRequestChecks, EachBadFieldIsNamedAndAGoodRequestKeepsItsValues) {
  const auto refused = [](const msg::Command& c) {
    std::string reason;
    const auto r = read_actuator_test(c, 4, reason);
    EXPECT_FALSE(r.has_value());
    return reason;
  };
  EXPECT_EQ(refused(actuator_test(4, 0.5, 0, 1.0)), "no rotor 4 in the vehicle file");
  EXPECT_EQ(refused(actuator_test(1.5, 0.5, 0, 1.0)), "no rotor 1.5 in the vehicle file");
  EXPECT_EQ(refused(actuator_test(-1, 0.5, 0, 1.0)), "no rotor -1 in the vehicle file");
  EXPECT_EQ(refused(actuator_test(NAN, 0.5, 0, 1.0)), "no rotor nan in the vehicle file");
  EXPECT_EQ(refused(actuator_test(0, 0.5, 2, 1.0)), "kind must be 0 (motor) or 1 (servo)");
  EXPECT_EQ(refused(actuator_test(0, 0.5, 0, 0.0)), "duration must be in (0, 3] s");
  EXPECT_EQ(refused(actuator_test(0, 0.5, 0, INFINITY)), "duration must be in (0, 3] s");
  EXPECT_EQ(refused(actuator_test(0, 0.5, 0, 3.5)), "duration must be in (0, 3] s")
      << "PX4 would cut it short at 3 s";
  EXPECT_EQ(refused(actuator_test(0, 1.01, 0, 1.0)),
            "motor value must be a thrust fraction in 0..1");
  EXPECT_EQ(refused(actuator_test(0, -0.1, 0, 1.0)),
            "motor value must be a thrust fraction in 0..1");
  EXPECT_EQ(refused(actuator_test(0, NAN, 1, 1.0)),
            "tilt beyond the servo range of the vehicle file");

  std::string reason;
  const auto servo = read_actuator_test(actuator_test(3, -0.4, 1, 3.0), 4, reason);
  ASSERT_TRUE(servo.has_value()) << reason;
  EXPECT_EQ(servo->rotor, 3u);
  EXPECT_TRUE(servo->servo);
  EXPECT_DOUBLE_EQ(servo->value, -0.4);
  EXPECT_DOUBLE_EQ(servo->duration_s, 3.0);
  const auto motor = read_actuator_test(actuator_test(0, 1.0, 0, 0.5), 4, reason);
  ASSERT_TRUE(motor.has_value()) << reason;
  EXPECT_FALSE(motor->servo);
  EXPECT_DOUBLE_EQ(motor->value, 1.0);
}

TEST(SimActuatorTest, KillEndsATestAtOnce) {
  Bench b;
  ASSERT_EQ(b.send(actuator_test(0, 0.4, 0, 3.0)), msg::ACK_ACCEPTED);
  b.run_s(0.2);
  EXPECT_EQ(b.send(plain(msg::CMD_KILL)), msg::ACK_ACCEPTED);
  b.run_s(0.2);
  EXPECT_FALSE(b.hal.actuator_test_running());
  EXPECT_TRUE(b.hal.core().props_fitted());
  EXPECT_LT(b.actuators().thrust_n[0], 0.05);
}

}  // namespace
}  // namespace omni::hal_sim
