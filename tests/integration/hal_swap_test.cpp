// HAL hot swap (issue 7, reused for issue 8): with the graph up and disarmed, omni-hal-sim is
// stopped and another HAL takes its place; the estimator, controller and allocator keep running
// (same pids) and then fly the square through the new HAL. The graph is omni-launch with
// sim.yaml in lockstep, on this test's own DDS domain and the default loopback-only profile; the
// flight is omni-fly --attach.
#include <gtest/gtest.h>
#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "domain_lease.hpp"
#include "process.hpp"
#include "wait.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

// The services omni-launch started, by binary name (/proc/<pid>/comm), found as its children.
std::map<std::string, pid_t> children_of(pid_t parent) {
  std::map<std::string, pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so read from the last ')'.
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent || state == 'Z') continue;
    std::ifstream comm(e.path() / "comm");
    std::string c;
    std::getline(comm, c);
    out[c] = static_cast<pid_t>(std::stol(name));
  }
  return out;
}

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0;
}

class HalSwap : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = std::to_string(test_domain());
    launcher_ = std::make_unique<Process>(
        std::vector<std::string>{OMNI_BIN_LAUNCH, OMNI_SIM_GRAPH, "--domain", domain_,
                                 "--qos-profile", "lockstep", "--arg", "hal-sim=--lockstep"});
    // Up means all four services report healthy.
    const RunResult status = run({OMNI_BIN_OMNICTL, "--domain", domain_, "--qos-profile",
                                  "lockstep", "status", "--expect", "4", "--timeout", "90"},
                                 120s);
    ASSERT_EQ(status.exit_code, 0) << status.output << launcher_->output();
    // omnictl hears the health topic before omni-launch has finished its bring-up; a HAL
    // stopped in between "ended before it was healthy" and the launcher stops the whole graph.
    ASSERT_TRUE(wait_until(
        [&] { return launcher_->output().find("graph 'sim' up") != std::string::npos; }, 30s))
        << launcher_->output();
    before_ = children_of(launcher_->pid());
    for (const char* s : {"omni-estimator", "omni-controller", "omni-allocator", "omni-hal-sim"}) {
      ASSERT_TRUE(before_.count(s)) << s << " not a child of omni-launch\n" << launcher_->output();
    }
  }

  void TearDown() override {
    for (auto& p : new_hal_) p->signal(SIGTERM);
    for (auto& p : new_hal_) p->wait(10s);
    new_hal_.clear();  // the destructors kill whatever is left of each group
    if (launcher_) {
      launcher_->signal(SIGTERM);
      EXPECT_TRUE(launcher_->wait(40s).has_value());
      launcher_.reset();
    }
  }

  // Stops omni-hal-sim by hand (SIGTERM, exit 0): under restart on-failure it stays down.
  void stop_hal_sim() {
    const pid_t hal = before_.at("omni-hal-sim");
    ASSERT_EQ(::kill(hal, SIGTERM), 0);
    // The launcher's own word, not a look at /proc: a process that ended and was restarted
    // between two looks would pass for one that never stopped.
    const std::string ended = "hal-sim (pid " + std::to_string(hal) + ") ended";
    const auto said_ended = [&] { return launcher_->output().find(ended) != std::string::npos; };
    ASSERT_TRUE(wait_until(said_ended, 15s))
        << "hal-sim (pid " << hal << (alive(hal) ? ", still running" : ", gone")
        << ") did not stop:\n"
        << file_tail_of_launcher();
    const std::string log = launcher_->output();
    const auto at = log.find(ended);
    const std::string line = log.substr(at, log.find('\n', at) - at);
    // A stop that hung in the middleware's teardown (seen twice in a hundred-odd runs, cause not
    // found: docs/ARCHITECTURE.md) ends by the HAL's stop deadline, and stays down too.
    const bool late = line.find(
                          "exit code 124 (asked to stop, its stop deadline ended it); stays "
                          "down") != std::string::npos;
    EXPECT_TRUE(line.find("exit code 0; stays down") != std::string::npos || late) << line;
    if (late) std::cout << "hal-sim stopped late:\n" << file_tail_of_launcher() << std::flush;
    // Long enough for a restart under the graph's backoff (0.2 s) to have shown.
    std::this_thread::sleep_for(1500ms);
    ASSERT_FALSE(children_of(launcher_->pid()).count("omni-hal-sim"))
        << "omni-launch restarted a HAL stopped on purpose:\n"
        << file_tail_of_launcher();
  }

  Process& start_hal(std::vector<std::string> argv) {
    for (const char* a : {"--domain", domain_.c_str(), "--qos-profile", "lockstep"}) {
      argv.emplace_back(a);
    }
    new_hal_.push_back(std::make_unique<Process>(std::move(argv)));
    return *new_hal_.back();
  }

  // omni-fly on the running graph; the report, or an empty node.
  YAML::Node fly_attached(const std::string& hal, RunResult& run_out) {
    dir_ = ::testing::TempDir() + "/hal-swap-" + hal;
    std::filesystem::remove_all(dir_);
    run_out = run({OMNI_BIN_FLY, "--attach", "--hal", hal, "--domain", domain_, "--out", dir_,
                   "--no-plots", "--timeout-s", "400"},
                  420s);
    try {
      return YAML::LoadFile(dir_ + "/report.json");
    } catch (const std::exception&) {
      return {};
    }
  }

  void expect_pipeline_kept() {
    const auto now = children_of(launcher_->pid());
    for (const char* s : {"omni-estimator", "omni-controller", "omni-allocator"}) {
      ASSERT_TRUE(now.count(s)) << s << " is gone";
      EXPECT_EQ(now.at(s), before_.at(s)) << s << " was restarted";
      EXPECT_TRUE(alive(before_.at(s))) << s;
    }
  }

  std::string explain(const RunResult& r) const {
    std::string out = r.output + "\n--- omni-launch\n" + file_tail_of_launcher();
    for (const auto& p : new_hal_)
      out += "\n--- new HAL pid " + std::to_string(p->pid()) + "\n" + p->output().substr(0, 20000);
    return out;
  }
  std::string file_tail_of_launcher() const {
    const std::string all = launcher_ ? launcher_->output() : "";
    return all.size() > 15000 ? all.substr(all.size() - 15000) : all;
  }

  std::string domain_;
  std::unique_ptr<Process> launcher_;
  std::vector<std::unique_ptr<Process>> new_hal_;
  std::map<std::string, pid_t> before_;
  std::string dir_;
};

void expect_flown(const YAML::Node& report, const RunResult& r, const std::string& why) {
  ASSERT_TRUE(report) << why;
  ASSERT_TRUE(report["completed"].as<bool>()) << why;
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_FALSE(report["crashed"].as<bool>());
  // Issue 7's omni bounds (fly_test.cpp).
  EXPECT_LE(report["attitude"]["max_abs_roll_deg"].as<double>(), 1.0) << why;
  EXPECT_LE(report["attitude"]["max_abs_pitch_deg"].as<double>(), 1.0) << why;
  EXPECT_LE(report["tracking"]["pos_rms_m"].as<double>(), 0.03) << why;
}

TEST_F(HalSwap, SimToSimKeepsThePipelineAndFlies) {
  stop_hal_sim();
  // The step timeout omni-fly gives the HALs it launches (FlyOptions::step_timeout_ms).
  start_hal({OMNI_BIN_HAL_SIM, "--lockstep", "--seed", "3", "--step-timeout-ms", "2000"});
  RunResult r;
  const YAML::Node report = fly_attached("hal-sim", r);
  expect_flown(report, r, explain(r));
  expect_pipeline_kept();
}

TEST_F(HalSwap, SimToPx4KeepsThePipelineAndFliesThroughTheEmulator) {
  stop_hal_sim();
  start_hal({OMNI_BIN_HAL_PX4, "--lockstep"});
  start_hal(
      {OMNI_BIN_PX4_EMULATOR, "--lockstep", "--imu-rate-hz", "250", "--step-timeout-ms", "2000"});
  RunResult r;
  const YAML::Node report = fly_attached("hal-px4", r);
  expect_flown(report, r, explain(r));
  expect_pipeline_kept();
  // The flight went through PX4's bridge in lockstep: the emulator stepped on hal-px4's
  // answers (its last tally line), thousands of them.
  const std::string log = new_hal_.back()->output();
  const auto at = log.rfind("lockstep answered ");
  ASSERT_NE(at, std::string::npos) << log.substr(0, 5000);
  EXPECT_GT(std::stol(log.substr(at + 18)), 2000) << log.substr(at, 80);
}

}  // namespace
}  // namespace omni::test
