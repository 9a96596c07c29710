// Restart policy: a killed service comes back after its backoff, learns its
// restart count and reports it in health; a clean stop under on-failure
// stays down; and a killed launcher takes its children with it.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>

#include "launch_fixture.hpp"
#include "omni/bus/node.hpp"
#include "omni/bus/topics.hpp"
#include "omni/msg/health.hpp"
#include "stand_in_node.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

// The latest health per pid, as any listener on the graph sees it.
class HealthListener {
 public:
  HealthListener() : node_("launch-test", test_node_options()) {
    node_.subscribe(bus::topics::health, [this](const msg::Health& h) {
      std::lock_guard lock(mutex_);
      restarts_[h.pid] = h.restarts;
      states_[h.pid] = h.state;
    });
  }
  // True once `pid` said it was restarted `restarts` times, in a running state.
  bool wait_for(pid_t pid, std::uint32_t restarts, std::chrono::milliseconds timeout) {
    return spin_until(
        [&] {
          std::lock_guard lock(mutex_);
          return restarts_.contains(pid) && restarts_[pid] == restarts &&
                 states_[pid] != msg::SERVICE_STARTING;
        },
        timeout, node_);
  }

 private:
  bus::Node node_;
  std::mutex mutex_;
  std::map<int, std::uint32_t> restarts_;
  std::map<int, std::uint8_t> states_;
};

pid_t wait_for_new_pid(Launch& launch, const std::string& name, pid_t old) {
  pid_t now = old;
  wait_until(
      [&] {
        const auto p = launch.pids();
        if (p.contains(name)) now = p.at(name);
        return now != old || !launch.process().running();
      },
      60s);
  return now;
}

TEST(LaunchRestart, AKilledServiceComesBackWithBackoffAndCountsItsRestarts) {
  TempFile graph(
      "graph: restart\n"
      "services:\n"
      "  - name: estimator\n"
      "    binary: omni-estimator\n"
      "    restart: on-failure\n"
      "    backoff: {initial_s: 0.3, max_s: 5}\n");
  HealthListener health;
  Launch launch(graph.path());
  ASSERT_TRUE(launch.wait_ready(1, 60s)) << launch.output();
  const pid_t first = launch.pids().at("estimator");
  ASSERT_TRUE(health.wait_for(first, 0, 30s)) << launch.output();

  ::kill(first, SIGKILL);
  const pid_t second = wait_for_new_pid(launch, "estimator", first);
  ASSERT_NE(second, first) << launch.output();
  EXPECT_TRUE(health.wait_for(second, 1, 30s)) << "no health with restarts=1 from the new pid\n"
                                               << launch.output();
  EXPECT_NE(launch.output().find("killed by signal 9; restart 1 in 0.3 s"), std::string::npos)
      << launch.output();

  // A second crash right away waits twice as long.
  ::kill(second, SIGKILL);
  const pid_t third = wait_for_new_pid(launch, "estimator", second);
  ASSERT_NE(third, second) << launch.output();
  EXPECT_TRUE(health.wait_for(third, 2, 30s)) << launch.output();
  EXPECT_NE(launch.output().find("restart 2 in 0.6 s"), std::string::npos) << launch.output();

  // Stopped on purpose, it exits 0, or 124 should its middleware teardown outrun its stop
  // deadline (a hang seen twice in a hundred-odd runs, HalSwap): on-failure leaves it down either
  // way, and with nothing left to supervise the launcher ends.
  ::kill(third, SIGTERM);
  const auto rc = launch.process().wait(30s);
  ASSERT_TRUE(rc.has_value()) << launch.output();
  const std::string out = launch.output();
  const bool clean = out.find("exit code 0; stays down (policy on-failure)") != std::string::npos;
  const bool late = out.find(
                        "exit code 124 (asked to stop, its stop deadline ended it); stays "
                        "down (policy on-failure)") != std::string::npos;
  EXPECT_TRUE(clean || late) << out;
  if (clean) {
    EXPECT_EQ(*rc, 0) << out;
  } else {
    EXPECT_EQ(*rc, 3) << "a stop that ran late is a failure to report\n" << out;
  }
  EXPECT_FALSE(pid_alive(third));
}

// What a program that is no omnirotor service exits with is its own: its 124 (timeout(1)'s) is
// an error to restart. Killed by SIGTERM, as a service is that is asked to stop before its
// handlers are in, it was asked to stop, and stays down.
TEST(LaunchRestart, OnFailureRestartsAnotherPrograms124AndLeavesDownAProcessAskedToStop) {
  TempFile graph(
      "graph: programs\n"
      "services:\n"
      "  - {name: quits, binary: sh, args: ['-c', 'sleep 1; exit 124'], health: false,\n"
      "     ready_after_s: 0.2, restart: on-failure, max_restarts: 1,\n"
      "     backoff: {initial_s: 0.2, max_s: 1}}\n"
      "  - {name: sleeper, binary: sleep, args: ['600'], health: false, ready_after_s: 0.2,\n"
      "     restart: on-failure}\n");
  Launch launch(graph.path());
  ASSERT_TRUE(launch.wait_ready(2, 60s)) << launch.output();
  const pid_t sleeper = launch.pids().at("sleeper");
  ::kill(sleeper, SIGTERM);
  // quits ends twice (its restart, then the limit); the launcher ends once nothing is left.
  ASSERT_TRUE(launch.process().wait(60s).has_value()) << launch.output();
  const std::string out = launch.output();
  EXPECT_NE(
      out.find("sleeper (pid " + std::to_string(sleeper) +
               ") ended, killed by signal 15 (asked to stop); stays down (policy on-failure)"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("exit code 124; restart 1 in 0.2 s"), std::string::npos) << out;
  EXPECT_NE(out.find("exit code 124; stays down (max_restarts reached)"), std::string::npos) << out;
  EXPECT_FALSE(pid_alive(sleeper));
}

TEST(LaunchRestart, AKilledLauncherLeavesNoOrphans) {
  TempFile graph(
      "graph: orphans\n"
      "services:\n"
      "  - {name: controller, binary: omni-controller}\n"
      "  - {name: allocator, binary: omni-allocator}\n");
  Launch launch(graph.path());
  ASSERT_TRUE(launch.wait_ready(2, 60s)) << launch.output();
  const auto pids = launch.pids();
  launch.process().signal(SIGKILL);
  ASSERT_TRUE(launch.process().wait(10s).has_value());
  for (const auto& [name, pid] : pids) {
    EXPECT_TRUE(wait_until([&] { return !pid_alive(pid); }, 20s))
        << name << " outlived omni-launch";
  }
}

}  // namespace
}  // namespace omni::test
