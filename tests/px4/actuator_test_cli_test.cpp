// omnictl actuator-test (issue 8, bring-up): the request it builds and when it refuses, then the
// command through omni-hal-px4 to the PX4 emulator's actuator test as real processes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "domain_lease.hpp"
#include "omni/ctl/actuator_test.hpp"
#include "process.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

ctl::ActuatorTestArgs args(std::vector<std::string> a, bool props_off = true) {
  ctl::ActuatorTestArgs t;
  t.props_off = props_off;
  t.args = std::move(a);
  return t;
}

TEST(ActuatorTestRequest, NeedsPropsOff) {
  EXPECT_THROW(ctl::make_actuator_test(args({"motor", "0", "0.2"}, false), "hal-px4", 1),
               std::invalid_argument);
}

TEST(ActuatorTestRequest, MotorIsAThrustFractionToTheNamedHal) {
  const auto r = ctl::make_actuator_test(args({"motor", "2", "0.25"}), "hal-px4", 7);
  EXPECT_EQ(r.primary, "hal-px4");
  EXPECT_EQ(r.command.target.view(), "hal-px4");
  EXPECT_EQ(r.command.kind, msg::CMD_ACTUATOR_TEST);
  EXPECT_EQ(r.command.command_id, 7u);
  EXPECT_EQ(r.command.param[0], 2.0);
  EXPECT_EQ(r.command.param[1], 0.25);
  EXPECT_EQ(r.command.param[2], 0.0);
  EXPECT_EQ(r.command.param[3], 1.0);
  EXPECT_THROW(ctl::make_actuator_test(args({"motor", "0", "1.5"}), "hal-px4", 1),
               std::invalid_argument);
  EXPECT_THROW(ctl::make_actuator_test(args({"motor", "-1", "0.1"}), "hal-px4", 1),
               std::invalid_argument);
  EXPECT_THROW(ctl::make_actuator_test(args({"motor", "0.5", "0.1"}), "hal-px4", 1),
               std::invalid_argument);
  EXPECT_THROW(ctl::make_actuator_test(args({"motor", "0", "nan"}), "hal-px4", 1),
               std::invalid_argument);
}

TEST(ActuatorTestRequest, ServoIsATiltInDegreesSentInRadians) {
  const auto r = ctl::make_actuator_test(args({"servo", "1", "-20"}), "hal-sim", 1);
  EXPECT_NEAR(r.command.param[1], -20.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_EQ(r.command.param[2], 1.0);
  EXPECT_THROW(ctl::make_actuator_test(args({"flap", "0", "1"}), "hal-sim", 1),
               std::invalid_argument);
  auto long_one = args({"servo", "0", "5"});
  long_one.duration_s = 30.0;
  EXPECT_THROW(ctl::make_actuator_test(long_one, "hal-sim", 1), std::invalid_argument);
}

TEST(ActuatorTestRequest, RefusedWhileArmedOrNotReady) {
  msg::HalStatus s{};
  s.hal_kind = msg::HAL_PX4;
  s.ready = true;
  EXPECT_FALSE(ctl::actuator_test_refusal(s).has_value());
  s.armed = true;
  ASSERT_TRUE(ctl::actuator_test_refusal(s).has_value());
  EXPECT_NE(ctl::actuator_test_refusal(s)->find("armed"), std::string::npos);
  s.armed = false;
  s.ready = false;
  EXPECT_TRUE(ctl::actuator_test_refusal(s).has_value());
  EXPECT_EQ(ctl::hal_name(s), "hal-px4");
  s.hal_kind = msg::HAL_SIM;
  EXPECT_EQ(ctl::hal_name(s), "hal-sim");
  // A HAL renamed with --name: by the kind its name begins with, else any.
  EXPECT_TRUE(ctl::may_be_hal(s, ""));
  EXPECT_TRUE(ctl::may_be_hal(s, "hal-sim-left"));
  EXPECT_FALSE(ctl::may_be_hal(s, "hal-px4-left"));
  EXPECT_FALSE(ctl::may_be_hal(s, "hal-px4"));
  EXPECT_TRUE(ctl::may_be_hal(s, "hal-left"));
}

RunResult omnictl(std::vector<std::string> a) {
  std::vector<std::string> argv{OMNI_BIN_OMNICTL, "--domain", std::to_string(test_domain())};
  argv.insert(argv.end(), a.begin(), a.end());
  return run(std::move(argv), 30s);
}

// hal-px4 is ready once PX4's data have been found plausible: the first motor test is tried until
// the HAL takes it (or 20 s pass). `hal` empty: the HAL heard.
RunResult first_motor_test(const std::string& hal) {
  std::vector<std::string> a{"actuator-test", "--props-off"};
  if (!hal.empty()) a.insert(a.end(), {"--hal", hal});
  a.insert(a.end(), {"motor", "0", "0.2", "--duration", "1", "--timeout", "5"});
  RunResult r;
  for (int i = 0; i < 40; ++i) {
    r = omnictl(a);
    if (r.exit_code == 0) break;
    std::this_thread::sleep_for(500ms);
  }
  return r;
}

TEST(ActuatorTestCli, MotorAndServoReachPx4sActuatorTestOnTheVehicleFilesOutputs) {
  const std::string d = std::to_string(test_domain());
  Process emulator({OMNI_BIN_PX4_EMULATOR, "--domain", d});
  Process hal({OMNI_BIN_HAL_PX4, "--domain", d});
  RunResult r = first_motor_test("");
  ASSERT_EQ(r.exit_code, 0) << r.output << hal.output();
  EXPECT_NE(r.output.find("hal-px4: ACCEPTED"), std::string::npos) << r.output;
  r = omnictl({"actuator-test", "--props-off", "servo", "1", "15", "--timeout", "5"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // Beyond the vehicle file's +-40 deg: the HAL refuses, nothing reaches PX4.
  r = omnictl({"actuator-test", "--props-off", "servo", "1", "60", "--timeout", "5"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  r = omnictl({"actuator-test", "motor", "0", "0.2"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--props-off"), std::string::npos) << r.output;
  emulator.signal(SIGTERM);
  emulator.wait(10s);
  // The vehicle file's rotor 0 is on motor output 0 (PX4 Motor1 = function 101) and rotor 1's
  // servo on servo output 1 (Servo2 = 202): the emulator saw those functions.
  const std::string log = emulator.output();
  EXPECT_NE(log.find("actuator test: motor 1 = 0.2"), std::string::npos) << log;
  EXPECT_NE(log.find("actuator test: servo 2"), std::string::npos) << log;
  EXPECT_EQ(log.find("actuator test: servo 2 = 1"), std::string::npos) << "60 deg got through";
}

// A hal-px4 given its own --name answers only commands for that name: omnictl reaches it by it.
TEST(ActuatorTestCli, ARenamedHalPx4IsTestedByItsName) {
  const std::string d = std::to_string(test_domain());
  Process emulator({OMNI_BIN_PX4_EMULATOR, "--domain", d});
  Process hal({OMNI_BIN_HAL_PX4, "--domain", d, "--name", "hal-px4-left"});
  RunResult r = first_motor_test("hal-px4-left");
  ASSERT_EQ(r.exit_code, 0) << r.output << hal.output();
  EXPECT_NE(r.output.find("hal-px4-left: ACCEPTED"), std::string::npos) << r.output;
  r = omnictl({"actuator-test", "--props-off", "--hal", "left", "motor", "0", "0.2"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a HAL's name begins with 'hal-'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace omni::test
