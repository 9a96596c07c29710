// omnictl's verbs against a real omni-controller process on this test's
// DDS domain: acks come back, refusals carry the controller's reason, and
// the exit status follows the primary responder.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "domain_lease.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "process.hpp"
#include "stand_in_node.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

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

// What CLI11 refuses exits 2 as well, naming the flag, at once: a HAL name no HAL can have (every
// HAL's begins with "hal-"; one renamed with --name is a HAL too) waited out the whole timeout
// before, and said only that no such HAL was heard.
TEST(OmnictlCommands, AFlagCli11RefusesExitsTwoNamingIt) {
  RunResult r = omnictl({"actuator-test", "--props-off", "--hal", "sim", "motor", "0", "0.2"});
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

// Another terminal's command stops this one's re-sends. The controller alone answers a disarm
// ("already disarmed") and no HAL does, so omnictl says it again every half second until the
// test sends a command of its own; an older command said again after a newer one would put it
// back in front (an arm after another terminal's kill armed a HAL that had missed the first).
TEST(OmnictlCommands, ANewerCommandFromAnotherSenderStopsTheResends) {
  Process controller(with_domain({OMNI_BIN_CONTROLLER}));
  bus::Node node("test", test_node_options());
  std::vector<std::pair<Clock::time_point, std::uint64_t>> omnictl_writes;
  auto sub = node.subscribe(bus::topics::command, [&](const msg::Command& c) {
    if (c.sender.view() == "omnictl") omnictl_writes.emplace_back(Clock::now(), c.command_id);
  });
  auto pub = node.publish(bus::topics::command);
  ASSERT_TRUE(spin_until([&] { return pub.matched() > 0; }, 30s, node)) << controller.output();
  spin_for(1s, node);  // every reader there is to match
  const int readers_before = pub.matched();

  Process ctl(with_domain({OMNI_BIN_OMNICTL, "disarm", "--timeout", "8"}));
  ASSERT_TRUE(spin_until([&] { return omnictl_writes.size() >= 2; }, 30s, node))
      << "omnictl's disarm was not said again: " << ctl.output();
  // The newer command must reach omnictl's own reader of `command`.
  ASSERT_TRUE(spin_until([&] { return pub.matched() > readers_before; }, 10s, node));
  msg::Command newer = runtime::make_command(42, "test", "controller", msg::CMD_HOLD);
  newer.hdr.stamp_ns = runtime::monotonic_ns();
  pub.write(newer);
  const auto written = Clock::now();
  ASSERT_TRUE(spin_until([&] { return !ctl.running(); }, 30s, node)) << ctl.output();
  const auto code = ctl.wait(1s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 4) << "no HAL answered: " << ctl.output();

  // A write omnictl made just before it heard the hold may still be on its way: one period's grace.
  int after = 0;
  for (const auto& [at, id] : omnictl_writes) after += at > written + 600ms ? 1 : 0;
  EXPECT_EQ(after, 0) << omnictl_writes.size() << " writes in all; " << ctl.output();
  EXPECT_NE(ctl.output().find("a newer command came (hold from 'test'): this one was not said "
                              "again after it"),
            std::string::npos)
      << ctl.output();
}

}  // namespace
}  // namespace omni::test
