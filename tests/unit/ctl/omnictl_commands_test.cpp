// omnictl's verbs against a real omni-controller process on this test's
// DDS domain: acks come back, refusals carry the controller's reason, and
// the exit status follows the primary responder.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "domain_lease.hpp"
#include "process.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> with_domain(std::vector<std::string> argv) {
  argv.insert(argv.begin() + 1, {"--domain", std::to_string(test_domain())});
  return argv;
}

RunResult omnictl(std::vector<std::string> args) {
  args.insert(args.begin(), OMNI_BIN_OMNICTL);
  return run(with_domain(std::move(args)), 60s);
}

TEST(OmnictlCommands, VerbsReachTheControllerAndReportItsAnswer) {
  Process controller(with_domain({OMNI_BIN_CONTROLLER}));
  // No estimator: arming is refused with the controller's reason.
  RunResult r = omnictl({"arm", "--timeout", "20"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 1) << r.output << controller.output();
  EXPECT_NE(r.output.find("controller: REJECTED (no vehicle_state received yet)"),
            std::string::npos)
      << r.output;

  r = omnictl({"mode", "conventional", "--timeout", "20"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("controller: ACCEPTED"), std::string::npos) << r.output;

  r = omnictl({"param", "velocity.xy_p", "-3", "--timeout", "20"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("velocity.xy_p: must be within"), std::string::npos) << r.output;

  // Nobody named allocator runs: the controller ignores it, omnictl times out.
  // (On a loaded machine discovery itself may outlast the timeout; that is
  // the same verdict.)
  r = omnictl({"allocator", "qp", "--timeout", "6"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 4) << r.output;
  EXPECT_TRUE(r.output.find("no answer from allocator") != std::string::npos ||
              r.output.find("no service listens") != std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("ACCEPTED"), std::string::npos) << r.output;
}

TEST(OmnictlCommands, BadArgumentsExitTwoWithoutSending) {
  const RunResult r = omnictl({"takeoff", "high"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("height: not a finite number"), std::string::npos) << r.output;
}

// What CLI11 refuses exits 2 as well, naming the flag, at once: a HAL name nobody answers to
// waited out the whole timeout before, and said only that no such HAL was heard.
TEST(OmnictlCommands, AFlagCli11RefusesExitsTwoNamingIt) {
  RunResult r = omnictl({"actuator-test", "--props-off", "--hal", "hal-sin", "motor", "0", "0.2"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--hal"), std::string::npos) << r.output;
  r = omnictl({"arm", "--timeout", "-1"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--timeout"), std::string::npos) << r.output;
  r = omnictl({"arm", "--help"});
  ASSERT_TRUE(r.exit_code.has_value());
  EXPECT_EQ(*r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace omni::test
