// What omni-launch says when it cannot run a graph: a bad file names the
// field, a missing binary is named, a service that dies at start fails the
// bring-up; and --check shows where each binary was found.
#include <gtest/gtest.h>

#include "launch_fixture.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

RunResult launch_once(std::vector<std::string> args) {
  args.insert(args.begin(), kLaunch);
  return run(std::move(args), 60s);
}

TEST(LaunchErrors, ABadGraphFileExits2NamingTheField) {
  TempFile graph(
      "graph: bad\n"
      "services:\n"
      "  - {name: estimator, binary: omni-estimator}\n"
      "  - {name: controller, binary: omni-controller, restart: sometimes}\n");
  const RunResult r = launch_once({graph.path()});
  EXPECT_EQ(r.exit_code.value_or(-1), 2) << r.output;
  EXPECT_NE(r.output.find(graph.path() + ": services[1].restart: expected one of"),
            std::string::npos)
      << r.output;
}

// Every missing binary is named, with its service, not only the first one met.
TEST(LaunchErrors, AMissingBinaryExits2NamingEachServiceWithoutOne) {
  TempFile graph(
      "graph: g\n"
      "services:\n"
      "  - {name: x, binary: omni-no-such-service}\n"
      "  - {name: estimator, binary: omni-estimator}\n"
      "  - {name: y, binary: omni-nor-this-one}\n");
  const RunResult r = launch_once({graph.path()});
  EXPECT_EQ(r.exit_code.value_or(-1), 2) << r.output;
  EXPECT_NE(r.output.find("service x: omni-no-such-service: not found in"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("service y: omni-nor-this-one: not found in"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("service estimator"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("[estimator]"), std::string::npos) << "nothing may start\n" << r.output;

  // --check shows the gap in its plan, fails that service, and still checks the others.
  const RunResult c = launch_once({graph.path(), "--check"});
  EXPECT_EQ(c.exit_code.value_or(-1), 2) << c.output;
  EXPECT_NE(c.output.find("  x: (not found) omni-no-such-service"), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("x fails its check:\nomni-no-such-service: not found in"),
            std::string::npos)
      << c.output;
  EXPECT_NE(c.output.find("y fails its check:\nomni-nor-this-one: not found in"), std::string::npos)
      << c.output;
  EXPECT_NE(c.output.find("  estimator: check passed"), std::string::npos) << c.output;
}

TEST(LaunchErrors, AServiceThatDiesAtStartFailsTheBringUpAndStopsTheRest) {
  TempFile graph(
      "graph: g\n"
      "services:\n"
      "  - {name: estimator, binary: omni-estimator}\n"
      "  - {name: controller, binary: omni-controller, args: [--no-such-flag], "
      "after: [estimator]}\n");
  const RunResult r = launch_once({graph.path(), "--domain", std::to_string(test_domain())});
  EXPECT_EQ(r.exit_code.value_or(-1), 1) << r.output;
  EXPECT_NE(r.output.find("bring-up failed: controller"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ended before it was healthy"), std::string::npos) << r.output;
  // The service's own complaint is in the log, behind its name.
  EXPECT_NE(r.output.find("[controller] "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stopping estimator"), std::string::npos) << r.output;
}

TEST(LaunchErrors, CheckPrintsThePlanWithTheBuildTreeBinaries) {
  const RunResult r = launch_once({kSimGraph, "--check", "--arg", "hal-sim=--seed=4"});
  ASSERT_EQ(r.exit_code.value_or(-1), 0) << r.output;
  const auto hal = r.output.find("hal-sim: /");
  ASSERT_NE(hal, std::string::npos) << r.output;
  EXPECT_NE(r.output.find("omni-hal-sim --seed=4", hal), std::string::npos) << r.output;
  EXPECT_LT(r.output.find("estimator: /"), hal) << r.output;
  // Each service checked itself, with the graph's arguments.
  for (const char* s : {"estimator", "controller", "allocator", "hal-sim"}) {
    EXPECT_NE(r.output.find(std::string("  ") + s + ": check passed"), std::string::npos)
        << s << "\n"
        << r.output;
  }
}

// A bad config file is found by --check, named with its service, before anything starts.
TEST(LaunchErrors, CheckRunsEachServicesOwnCheckAndNamesTheOneThatFails) {
  TempFile config("attitude: {roll_p: -1}\n");
  TempFile graph(
      "graph: g\n"
      "services:\n"
      "  - {name: estimator, binary: omni-estimator}\n"
      "  - {name: controller, binary: omni-controller, args: [--config, " +
      config.path() +
      "]}\n"
      "  - {name: mute, binary: sleep, args: ['60']}\n");
  const RunResult r = launch_once({graph.path(), "--check"});
  EXPECT_EQ(r.exit_code.value_or(-1), 2) << r.output;
  EXPECT_NE(r.output.find("controller fails its check"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(config.path() + ": attitude.roll_p"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  estimator: check passed"), std::string::npos) << r.output;
  // `sleep` has no --check: it is looked up, never run with arguments it does not know.
  EXPECT_NE(r.output.find("  mute: no --check, not run"), std::string::npos) << r.output;

  // Flags a service refuses only past its files (NatNet without a rigid body, a pause in real
  // time) are judged by the check as well.
  const RunResult f = launch_once({kSimGraph, "--check", "--arg", "estimator=--mocap-source=natnet",
                                   "--arg", "hal-sim=--run-until=3"});
  EXPECT_EQ(f.exit_code.value_or(-1), 2) << f.output;
  EXPECT_NE(f.output.find("one must select the rigid body"), std::string::npos) << f.output;
  EXPECT_NE(f.output.find("--run-until: only a lockstep HAL can pause"), std::string::npos)
      << f.output;
}

TEST(LaunchErrors, ABadFlagExits2) {
  const RunResult r = launch_once({kSimGraph, "--dds", "zeromq"});
  EXPECT_EQ(r.exit_code.value_or(0), 2) << r.output;
  EXPECT_NE(r.output.find("--dds"), std::string::npos) << r.output;
}

// Up once, then gone for good while the rest still comes up: the graph can never be whole, and
// what waits on it would wait for ever. Before, the launcher hung there without a word.
TEST(LaunchErrors, AServiceThatEndsAndStaysDownDuringTheBringUpFailsIt) {
  TempFile graph(
      "graph: g\n"
      "services:\n"
      "  - {name: agent, binary: sleep, args: ['1'], health: false, ready_after_s: 0.2, "
      "restart: never}\n"
      "  - {name: slow, binary: sleep, args: ['60'], health: false, ready_after_s: 20, "
      "after: [agent]}\n");
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = launch_once({graph.path(), "--domain", std::to_string(test_domain())});
  EXPECT_EQ(r.exit_code.value_or(-1), 1) << r.output;
  EXPECT_NE(r.output.find("bring-up failed: agent"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stays down (policy never)"), std::string::npos) << r.output;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 15s) << "not after slow's 20 s";
  EXPECT_NE(r.output.find("stopped slow"), std::string::npos) << r.output;
}

TEST(LaunchErrors, AServiceThatNeverReportsHealthFailsTheBringUp) {
  // `sleep` runs but publishes no health: as an omnirotor service it is not up.
  TempFile graph(
      "graph: g\n"
      "services:\n"
      "  - {name: mute, binary: sleep, args: ['60'], health_timeout_s: 0.5}\n");
  const RunResult r = launch_once({graph.path(), "--domain", std::to_string(test_domain())});
  EXPECT_EQ(r.exit_code.value_or(-1), 1) << r.output;
  EXPECT_NE(r.output.find("did not report healthy within 0.5 s (health_timeout_s)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("stopped mute"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace omni::test
