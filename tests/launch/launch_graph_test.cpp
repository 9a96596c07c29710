// omni-launch runs deploy/graphs/sim.yaml with the real services: in
// dependency order, each healthy before its dependents start, every line
// prefixed, the bus settings passed to every process, and a reverse-order
// stop on SIGTERM or SIGINT that leaves no process behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include "launch_fixture.hpp"
#include "omni/launch/cpu_list.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

const std::vector<std::string> kPipeline{"estimator", "controller", "allocator"};

// The whole line of `text` that holds position `at`.
std::string line_of(const std::string& text, std::size_t at) {
  const auto begin = text.rfind('\n', at);
  const auto from = begin == std::string::npos ? 0 : begin + 1;
  return text.substr(from, text.find('\n', at) - from);
}

TEST(LaunchSim, StartsInDependencyOrderPrefixesLogsAndStopsInReverseOnSigterm) {
  Launch launch(kSimGraph);
  ASSERT_TRUE(launch.wait_ready(4, 90s)) << launch.output();
  const auto pids = launch.pids();
  const std::string up = launch.output();

  // The HAL starts only once the three services it comes after are healthy.
  const auto hal_started = up.find("started hal-sim");
  ASSERT_NE(hal_started, std::string::npos) << up;
  for (const auto& name : kPipeline) {
    const auto healthy = up.find(name + " healthy (pid " + std::to_string(pids.at(name)));
    ASSERT_NE(healthy, std::string::npos) << name << "\n" << up;
    EXPECT_LT(healthy, hal_started) << name << "\n" << up;
  }
  EXPECT_NE(up.find("hal-sim healthy (pid " + std::to_string(pids.at("hal-sim"))),
            std::string::npos)
      << up;

  // Each service's own start-up line, behind its name, shows it got the
  // graph's backend and this test's domain.
  const std::string bus = " on fastdds domain " + std::to_string(test_domain());
  for (const auto& [name, pid] : pids) {
    const auto at = up.find("pid " + std::to_string(pid) + bus);
    ASSERT_NE(at, std::string::npos) << name << "\n" << up;
    EXPECT_EQ(line_of(up, at).rfind("[" + name + "] 20", 0), 0u) << line_of(up, at);
  }

  launch.process().signal(SIGTERM);
  const auto rc = launch.process().wait(60s);
  const std::string out = launch.output();
  ASSERT_TRUE(rc.has_value()) << out;
  EXPECT_EQ(*rc, 0) << out;
  std::size_t at = 0;
  for (const char* name : {"hal-sim", "allocator", "controller", "estimator"}) {
    const auto stop = out.find(std::string("stopping ") + name, at);
    ASSERT_NE(stop, std::string::npos) << name << " not stopped in reverse order\n" << out;
    at = stop;
    // SIGTERM reached the service itself: it stopped cleanly.
    EXPECT_NE(out.find("stopped " + std::string(name) + " (pid " + std::to_string(pids.at(name)) +
                       ", exit code 0)"),
              std::string::npos)
        << out;
  }
  for (const auto& [name, pid] : pids) EXPECT_FALSE(pid_alive(pid)) << name << " survived";
  EXPECT_TRUE(launch.process().group_gone());
}

TEST(LaunchSim, DdsFlagReachesEveryProcessAndSigintStopsTheGraph) {
  Launch launch(kSimGraph, {"--dds", "cyclonedds"});
  ASSERT_TRUE(launch.wait_ready(4, 90s)) << launch.output();
  const auto pids = launch.pids();

  const RunResult status =
      run({kOmnictlBin, "--dds", "cyclonedds", "--domain", std::to_string(test_domain()), "status",
           "--expect", "4", "--timeout", "30"},
          60s);
  ASSERT_EQ(status.exit_code.value_or(-1), 0) << status.output << launch.output();
  for (const auto& [name, pid] : pids) {
    const auto row = status.output.find(std::to_string(pid));
    ASSERT_NE(row, std::string::npos) << name << "\n" << status.output;
    const auto eol = status.output.find('\n', row);
    EXPECT_NE(status.output.substr(row, eol - row).find("cyclonedds"), std::string::npos)
        << status.output;
  }

  launch.process().signal(SIGINT);
  const auto rc = launch.process().wait(60s);
  ASSERT_TRUE(rc.has_value()) << launch.output();
  EXPECT_EQ(*rc, 0) << launch.output();
  for (const auto& [name, pid] : pids) EXPECT_FALSE(pid_alive(pid)) << name << " survived";
}

// nullopt once the thread is gone: a DDS library may end a thread while this reads.
std::optional<std::string> cpus_allowed(const std::filesystem::path& status_file) {
  std::ifstream in(status_file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("Cpus_allowed_list:", 0) == 0)
      return line.substr(line.find_first_not_of(" \t", 18));
  }
  return std::nullopt;
}

// Pinned before exec, so every thread a DDS library starts later is pinned too.
TEST(LaunchSim, CpusFlagPinsEveryServiceAndAllItsThreads) {
  const std::vector<int> mine = launch::allowed_cpus();
  ASSERT_FALSE(mine.empty());
  const std::string cpu = std::to_string(mine.back());
  Launch launch(kSimGraph, {"--cpus", cpu});
  ASSERT_TRUE(launch.wait_ready(4, 90s)) << launch.output();
  const auto pids = launch.pids();
  for (const auto& [name, pid] : pids) {
    std::error_code ec;
    int threads = 0;
    for (const auto& task :
         std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
      const auto allowed = cpus_allowed(task.path() / "status");
      if (!allowed) continue;
      EXPECT_EQ(*allowed, cpu) << name << " thread " << task.path();
      ++threads;
    }
    ASSERT_FALSE(ec) << name << ": " << ec.message();
    EXPECT_GT(threads, 1) << name << ": a DDS participant runs threads of its own";
  }
  launch.process().signal(SIGTERM);
  ASSERT_TRUE(launch.process().wait(60s).has_value()) << launch.output();
  for (const auto& [name, pid] : pids) EXPECT_FALSE(pid_alive(pid)) << name << " survived";
}

TEST(LaunchSim, AMixedGraphRunsEachServiceOnItsOwnBackend) {
  TempFile graph(
      "graph: mixed\n"
      "services:\n"
      "  - {name: estimator, binary: omni-estimator, dds: cyclonedds}\n"
      "  - {name: controller, binary: omni-controller, after: [estimator]}\n");
  Launch launch(graph.path());
  ASSERT_TRUE(launch.wait_ready(2, 60s)) << launch.output();
  const std::string out = launch.output();
  const std::string domain = " domain " + std::to_string(test_domain());
  const auto pids = launch.pids();
  const auto est =
      out.find("pid " + std::to_string(pids.at("estimator")) + " on cyclonedds" + domain);
  ASSERT_NE(est, std::string::npos) << out;
  EXPECT_EQ(line_of(out, est).rfind("[estimator] ", 0), 0u) << line_of(out, est);
  EXPECT_NE(out.find("pid " + std::to_string(pids.at("controller")) + " on fastdds" + domain),
            std::string::npos)
      << out;
  launch.process().signal(SIGTERM);
  EXPECT_EQ(launch.process().wait(30s).value_or(-1), 0) << launch.output();
}

TEST(LaunchSim, AProcessWithoutHealthIsReadyAfterItsDelayAndStoppedInOrder) {
  // As the XRCE agent in companion.yaml: found on PATH, no health of its own.
  TempFile graph(
      "graph: agent\n"
      "services:\n"
      "  - {name: agent, binary: sleep, args: ['600'], health: false, ready_after_s: 0.3}\n"
      "  - {name: estimator, binary: omni-estimator, after: [agent]}\n");
  Launch launch(graph.path());
  ASSERT_TRUE(launch.wait_ready(2, 60s)) << launch.output();
  const auto pids = launch.pids();
  const std::string up = launch.output();
  const auto agent_ready = up.find("agent running (pid " + std::to_string(pids.at("agent")));
  ASSERT_NE(agent_ready, std::string::npos) << up;
  EXPECT_LT(agent_ready, up.find("started estimator")) << up;
  launch.process().signal(SIGTERM);
  ASSERT_EQ(launch.process().wait(30s).value_or(-1), 0) << launch.output();
  const std::string out = launch.output();
  EXPECT_LT(out.find("stopping estimator"), out.find("stopping agent")) << out;
  // sleep does not catch SIGTERM, and that is how it ended.
  EXPECT_NE(out.find("stopped agent (pid " + std::to_string(pids.at("agent")) +
                     ", killed by signal 15 (asked to stop))"),
            std::string::npos)
      << out;
  for (const auto& [name, pid] : pids) EXPECT_FALSE(pid_alive(pid)) << name << " survived";
}

}  // namespace
}  // namespace omni::test
