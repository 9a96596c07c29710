// Every executable answers --help, and a bad flag, environment value or
// vehicle file stops it with a message that names the culprit.
#include <gtest/gtest.h>

#include <csignal>
#include <thread>

#include "graph_fixture.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

TEST(ServiceFlags, EveryExecutableAnswersHelp) {
  for (const auto* bin : {&kEstimator, &kController, &kAllocator, &kHalSim, &kOmnictl}) {
    const RunResult r = run({*bin, "--help"}, 10s);
    ASSERT_TRUE(r.exit_code.has_value()) << *bin;
    EXPECT_EQ(*r.exit_code, 0) << *bin << "\n" << r.output;
    EXPECT_NE(r.output.find("--domain"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--dds"), std::string::npos) << r.output;
  }
}

TEST(ServiceFlags, AnUnknownBackendIsRejectedNamingTheFlag) {
  for (const auto* bin : {&kEstimator, &kController, &kAllocator, &kHalSim}) {
    const RunResult r = run({*bin, "--dds", "opendds"}, 10s);
    ASSERT_TRUE(r.exit_code.has_value()) << *bin;
    EXPECT_EQ(*r.exit_code, 2) << *bin << " exits as for a bad file\n" << r.output;
    EXPECT_NE(r.output.find("--dds"), std::string::npos) << r.output;
  }
}

// omnictl tells a HAL's answer by its name's prefix: a HAL named otherwise had its accepted arm
// taken back as one no HAL answered.
TEST(ServiceFlags, AHalNamedWithoutTheHalPrefixIsRejectedNamingTheFlag) {
  const RunResult bad = run({kHalSim, "--name", "left", "--check"}, 10s);
  ASSERT_TRUE(bad.exit_code.has_value());
  EXPECT_EQ(*bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--name"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("'hal-'"), std::string::npos) << bad.output;
  for (const auto& [bin, name] : {std::pair{&kHalSim, "hal-left"}, {&kEstimator, "estimator-2"}}) {
    const RunResult good = run({*bin, "--name", name, "--check"}, 10s);
    ASSERT_TRUE(good.exit_code.has_value()) << name;
    EXPECT_EQ(*good.exit_code, 0) << name << "\n" << good.output;
  }
}

// omni-estimator on NatNet with `flag` set to each of `values`: refused (exit 2), naming the flag.
void expect_natnet_flag_refused(const std::string& flag,
                                std::initializer_list<const char*> values) {
  for (const char* value : values) {
    const RunResult r = run(
        {kEstimator, "--mocap-source", "natnet", "--natnet-rigid-body-id", "1", flag, value}, 10s);
    ASSERT_TRUE(r.exit_code.has_value()) << value;
    EXPECT_EQ(*r.exit_code, 2) << value << "\n" << r.output;
    EXPECT_NE(r.output.find(flag), std::string::npos) << r.output;
  }
}

TEST(ServiceFlags, ANatNetVersionTheDecoderCannotReadIsRejectedNamingTheFlag) {
  expect_natnet_flag_refused("--natnet-version", {"2.9", "4", "four.one"});
}

// A turn of NaN would rotate every pose into NaN, each then refused: the filter would never start.
TEST(ServiceFlags, ANatNetYawOffsetThatIsNotANumberIsRejectedNamingTheFlag) {
  expect_natnet_flag_refused("--natnet-yaw-offset-deg", {"nan", "inf", "720"});
}

// Motive tells its clock rate only when asked: a receiver that only listens and was not given it
// could stamp no frame, and said nothing but "waiting for mocap".
TEST(ServiceFlags, ListeningOnlyToNatNetWithoutItsClockRateIsRefusedNamingTheFlag) {
  const RunResult r =
      run({kEstimator, "--mocap-source", "natnet", "--natnet-rigid-body-id", "1", "--check"}, 10s);
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--natnet-clock-hz: listening only"), std::string::npos) << r.output;
  for (const std::vector<std::string>& fix :
       {std::vector<std::string>{"--natnet-clock-hz", "1000000"},
        std::vector<std::string>{"--natnet-server", "127.0.0.1"}}) {
    std::vector<std::string> argv{kEstimator, "--mocap-source", "natnet", "--natnet-rigid-body-id",
                                  "1",        "--check"};
    argv.insert(argv.end(), fix.begin(), fix.end());
    const RunResult ok = run(argv, 10s);
    ASSERT_TRUE(ok.exit_code.has_value()) << fix[0];
    EXPECT_EQ(*ok.exit_code, 0) << fix[0] << "\n" << ok.output;
  }
}

// Motive's and a ROS 2 node's poses are stamped on this computer's clock, never on a lockstep
// HAL's sim time: every one would be refused, and the estimator hold the imus waiting for them.
TEST(ServiceFlags, AMocapSourceInRealTimeIsRefusedInLockstep) {
  for (const char* source : {"natnet", "ros2"}) {
    const RunResult r = run({kEstimator, "--domain", std::to_string(test_domain()), "--qos-profile",
                             "lockstep", "--mocap-source", source, "--natnet-rigid-body-id", "1"},
                            20s);
    ASSERT_TRUE(r.exit_code.has_value()) << source;
    EXPECT_EQ(*r.exit_code, 2) << source << "\n" << r.output;
    EXPECT_NE(r.output.find(std::string("--mocap-source ") + source), std::string::npos)
        << r.output;
  }
}

// A terminal that goes away (an SSH session dropped) stops a service run by hand cleanly, as
// SIGINT does; one started under nohup means to outlive it and does.
TEST(ServiceFlags, AHangupStopsAServiceCleanlyUnlessItRunsUnderNohup) {
  const std::vector<std::string> estimator{kEstimator, "--domain", std::to_string(test_domain())};
  {
    Process p(estimator);
    std::this_thread::sleep_for(1500ms);
    ASSERT_TRUE(p.running()) << p.output();
    p.signal(SIGHUP);
    const auto code = p.wait(10s);
    ASSERT_TRUE(code) << p.output();
    EXPECT_EQ(*code, 0) << "a clean stop\n" << p.output();
  }
  std::vector<std::string> nohup{"/usr/bin/nohup"};
  nohup.insert(nohup.end(), estimator.begin(), estimator.end());
  Process p(nohup);
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(p.running()) << p.output();
  p.signal(SIGHUP);
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(p.running()) << "nohup's SIGHUP stays ignored\n" << p.output();
  p.signal(SIGTERM);
  const auto code = p.wait(10s);
  ASSERT_TRUE(code) << p.output();
  EXPECT_EQ(*code, 0) << p.output();
}

TEST(ServiceFlags, ABadEnvironmentValueIsRejectedNamingTheVariable) {
  const RunResult r = run({kEstimator}, 10s, {{"OMNI_DOMAIN", "banana"}});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("OMNI_DOMAIN"), std::string::npos) << r.output;
  // The stop budget omni-launch passes (runtime::stop_budget_from_env), refused before the bus is
  // joined.
  for (const auto* bin : {&kEstimator, &kController, &kAllocator, &kHalSim}) {
    const RunResult s = run({*bin, "--domain", std::to_string(test_domain())}, 10s,
                            {{"OMNI_STOP_TIMEOUT_S", "5 s"}});
    ASSERT_TRUE(s.exit_code.has_value()) << *bin;
    EXPECT_EQ(*s.exit_code, 2) << *bin << "\n" << s.output;
    EXPECT_NE(s.output.find("OMNI_STOP_TIMEOUT_S"), std::string::npos) << s.output;
  }
}

TEST(ServiceFlags, ABadVehicleFileIsRejectedNamingTheField) {
  const std::string bad = std::string(OMNI_SOURCE_DIR) + "/tests/data/vehicles/too_few_rotors.yaml";
  for (const auto* bin : {&kAllocator, &kHalSim}) {
    const RunResult r =
        run({*bin, "--domain", std::to_string(test_domain()), "--vehicle", bad}, 20s);
    ASSERT_TRUE(r.exit_code.has_value());
    EXPECT_EQ(*r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("too_few_rotors.yaml"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("rotors"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace omni::test
