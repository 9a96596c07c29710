// The whole graph flies the paper's square through omni-fly (lockstep, DDS, every process),
// and the report says what the paper saw: level in omni mode, tilted in conventional mode.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "domain_lease.hpp"
#include "process.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

struct Flight {
  RunResult run;
  YAML::Node report;
  std::string dir;
};

Flight fly(const std::string& name, std::vector<std::string> args) {
  Flight f;
  f.dir = ::testing::TempDir() + "/fly-" + name;
  std::filesystem::remove_all(f.dir);
  std::vector<std::string> argv{OMNI_BIN_FLY,  "--domain", std::to_string(test_domain()),
                                "--out",       f.dir,      "--no-plots",
                                "--timeout-s", "400"};
  argv.insert(argv.end(), args.begin(), args.end());
  f.run = run(argv, 320s);
  try {
    f.report = YAML::LoadFile(f.dir + "/report.json");
  } catch (const std::exception&) {
  }
  return f;
}

std::string explain(const Flight& f) {
  std::string log;
  if (std::FILE* in = std::fopen((f.dir + "/launch.log").c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, in)) > 0) log.append(buf, n);
    std::fclose(in);
  }
  if (log.size() > 20000) log = log.substr(log.size() - 20000);
  return f.run.output + "\n--- launch.log (tail)\n" + log;
}

// The launch log's lines that say why a service refused something or a step was missed.
std::string refusals(const Flight& f) {
  std::string out;
  if (std::FILE* in = std::fopen((f.dir + "/launch.log").c_str(), "r")) {
    char line[2048];
    while (std::fgets(line, sizeof line, in)) {
      const std::string l(line);
      if (l.find("reject") != std::string::npos || l.find("missed") != std::string::npos ||
          l.find("said it") != std::string::npos)
        out += l;
    }
    std::fclose(in);
  }
  return out.size() > 8000 ? out.substr(0, 8000) : out;
}

// `text` into the test's temporary directory as `name`; its path.
std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

double num(const Flight& f, const char* a, const char* b = nullptr) {
  return b ? f.report[a][b].as<double>() : f.report[a].as<double>();
}

TEST(FlySquare, OmniModeFliesItLevel) {
  const Flight f = fly("omni", {"--mode", "omni", "--allocator", "pseudo_inverse"});
  ASSERT_TRUE(f.report) << explain(f);
  ASSERT_TRUE(f.report["completed"].as<bool>()) << explain(f);
  EXPECT_EQ(f.run.exit_code, 0);
  EXPECT_FALSE(f.report["crashed"].as<bool>());
  EXPECT_LE(num(f, "attitude", "max_abs_roll_deg"), 1.0) << explain(f);
  EXPECT_LE(num(f, "attitude", "max_abs_pitch_deg"), 1.0);
  // Issue 7's bound, with the default sensor noise.
  EXPECT_LE(num(f, "tracking", "pos_rms_m"), 0.03) << explain(f);
  EXPECT_GT(num(f, "tracking", "samples"), 5000);
  EXPECT_EQ(num(f, "missed_steps"), 0);
  EXPECT_TRUE(std::filesystem::exists(f.dir + "/ground_truth.csv"));
}

TEST(FlySquare, ConventionalModeTiltsToFlyIt) {
  const Flight f = fly("conventional", {"--mode", "conventional", "--allocator", "conventional"});
  ASSERT_TRUE(f.report) << explain(f);
  ASSERT_TRUE(f.report["completed"].as<bool>()) << explain(f);
  EXPECT_GE(
      std::max(num(f, "attitude", "max_abs_roll_deg"), num(f, "attitude", "max_abs_pitch_deg")),
      5.0);
  RecordProperty("pos_rms_m", std::to_string(num(f, "tracking", "pos_rms_m")));
}

TEST(FlySquare, TheConstrainedAllocatorFliesItLevelToo) {
  const Flight f = fly("constrained", {"--mode", "omni", "--allocator", "constrained"});
  ASSERT_TRUE(f.report) << explain(f);
  ASSERT_TRUE(f.report["completed"].as<bool>()) << explain(f);
  EXPECT_LE(num(f, "attitude", "max_abs_roll_deg"), 1.0);
  EXPECT_LE(num(f, "attitude", "max_abs_pitch_deg"), 1.0);
  EXPECT_LE(num(f, "tracking", "pos_rms_m"), 0.03);
}

// Live swaps in flight: acknowledged, no step missed, and no bump beyond the flight's own error.
TEST(FlySquare, AllocatorsSwapLiveWithoutABump) {
  const Flight base = fly("swap-base", {"--mark", "4", "--mark", "10"});
  ASSERT_TRUE(base.report) << explain(base);
  ASSERT_TRUE(base.report["completed"].as<bool>()) << explain(base);
  const Flight swapped = fly("swap", {"--swap", "4:constrained", "--swap", "10:pseudo_inverse"});
  ASSERT_TRUE(swapped.report) << explain(swapped);
  ASSERT_TRUE(swapped.report["completed"].as<bool>()) << explain(swapped);
  ASSERT_EQ(swapped.report["swaps"].size(), 2u);
  // Accepted, and flown: "..., but the allocator stayed on ..." would follow a dropped one.
  for (const auto& s : swapped.report["swaps"]) {
    EXPECT_TRUE(s.as<std::string>().ends_with(": accepted")) << s.as<std::string>();
  }
  EXPECT_EQ(num(swapped, "missed_steps"), 0);
  const auto b = base.report["window_pos_max_m"];
  const auto w = swapped.report["window_pos_max_m"];
  ASSERT_EQ(b.size(), 2u);
  ASSERT_EQ(w.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LE(w[i].as<double>(), b[i].as<double>() + 0.02) << "swap " << i;
  }
}

// deploy/graphs/sim.yaml with `edit` made to its text: a graph file of the user's own.
std::string sim_graph_with(const std::string& name,
                           const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text;
  if (std::FILE* in =
          std::fopen((std::string(OMNI_SOURCE_DIR) + "/deploy/graphs/sim.yaml").c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, in)) > 0) text.append(buf, n);
    std::fclose(in);
  }
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) ADD_FAILURE() << "sim.yaml has no '" << from << "'";
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  std::FILE* out = std::fopen(path.c_str(), "w");
  std::fwrite(text.data(), 1, text.size(), out);
  std::fclose(out);
  return path;
}

// The lines a service logged in the flight's launch.log, by the launcher's name prefix.
std::string logged_by(const Flight& f, const std::string& service) {
  std::string out;
  if (std::FILE* in = std::fopen((f.dir + "/launch.log").c_str(), "r")) {
    char line[2048];
    while (std::fgets(line, sizeof line, in)) {
      if (std::string(line).find("[" + service + "]") != std::string::npos) out += line;
    }
    std::fclose(in);
  }
  return out;
}

// --dds puts every process on one backend, whatever the file says; without it, the file's
// backends hold service by service, and the report says which ran where.
TEST(FlySquare, OnCycloneDdsAndOnAMixedGraph) {
  const Flight cyclone = fly("cyclone", {"--dds", "cyclonedds"});
  ASSERT_TRUE(cyclone.report) << explain(cyclone);
  EXPECT_TRUE(cyclone.report["completed"].as<bool>()) << explain(cyclone);
  EXPECT_LE(num(cyclone, "attitude", "max_abs_roll_deg"), 1.0);
  EXPECT_EQ(cyclone.report["dds"].as<std::string>(), "cyclonedds");
  EXPECT_NE(logged_by(cyclone, "hal-sim").find("on cyclonedds"), std::string::npos)
      << explain(cyclone);
  // The estimator by the graph file, the allocator by its own flag through omni-launch: the
  // report says what each service itself said it ran on.
  const std::string graph = sim_graph_with(
      "mixed", {{"binary: omni-estimator", "binary: omni-estimator\n    dds: cyclonedds"}});
  const Flight mixed = fly(
      "mixed", {"--graph", graph, "--launch-arg=--arg", "--launch-arg=allocator=--dds=cyclonedds"});
  ASSERT_TRUE(mixed.report) << explain(mixed);
  EXPECT_TRUE(mixed.report["completed"].as<bool>()) << explain(mixed);
  EXPECT_EQ(mixed.report["dds"].as<std::string>(), "mixed");
  EXPECT_EQ(mixed.report["dds_by_service"]["estimator"].as<std::string>(), "cyclonedds");
  EXPECT_EQ(mixed.report["dds_by_service"]["allocator"].as<std::string>(), "cyclonedds");
  EXPECT_EQ(mixed.report["dds_by_service"]["controller"].as<std::string>(), "fastdds");
  for (const char* s : {"estimator", "allocator"}) {
    EXPECT_NE(logged_by(mixed, s).find("on cyclonedds"), std::string::npos) << s << explain(mixed);
  }
  for (const char* s : {"controller", "hal-sim"}) {
    EXPECT_NE(logged_by(mixed, s).find("on fastdds"), std::string::npos) << s << explain(mixed);
  }
}

// DESIGN.md §5 through every process: omni-fly pauses the lockstep HAL wherever it sends a
// command, so two flights with the same seed are the same flight, whatever the machine's load.
TEST(FlySquare, TheSameSeedFliesTheSameFlightThroughTheWholeGraph) {
  const Flight a = fly("seed-a", {"--seed", "7"});
  const Flight b = fly("seed-b", {"--seed", "7"});
  ASSERT_TRUE(a.report) << explain(a);
  ASSERT_TRUE(b.report) << explain(b);
  ASSERT_TRUE(a.report["completed"].as<bool>()) << explain(a);
  ASSERT_TRUE(b.report["completed"].as<bool>()) << explain(b);
  const std::set<std::string> machine_dependent{
      "wall_time_s", "flight_wall_time_s", "realtime_factor", "latency_us", "repeated_samples"};
  std::size_t compared = 0;
  for (const auto& kv : a.report) {
    const auto key = kv.first.as<std::string>();
    if (machine_dependent.count(key)) continue;
    ASSERT_TRUE(b.report[key]) << key;
    EXPECT_EQ(YAML::Dump(kv.second), YAML::Dump(b.report[key])) << key << "\n--- a\n"
                                                                << refusals(a) << "--- b\n"
                                                                << refusals(b);
    ++compared;
  }
  EXPECT_GE(compared, 15u);
  EXPECT_GT(num(a, "tracking", "samples"), 5000);
}

std::string read_text(const std::string& path) {
  std::string text;
  if (std::FILE* in = std::fopen(path.c_str(), "r")) {
    char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, in)) > 0) text.append(buf, n);
    std::fclose(in);
  }
  return text;
}

// Ctrl-C, a supervisor's SIGTERM or a hangup (the SSH session gone) in the middle of a flight: the
// graph goes down, every topic's recording is flushed whole, and the report says why the flight
// did not complete. What was recorded is on disk as the flight goes, so even a second signal
// during the graph's stop, or SIGKILL, loses at most the last second.
void interrupt_a_flight(int signo, const char* name) {
  SCOPED_TRACE(name);
  const std::string dir = ::testing::TempDir() + "/fly-interrupted-" + name;
  std::filesystem::remove_all(dir);
  Process fly({OMNI_BIN_FLY, "--domain", std::to_string(test_domain()), "--out", dir, "--no-plots",
               "--timeout-s", "400"});
  const auto start = std::chrono::steady_clock::now();
  while (fly.output().find("graph up") == std::string::npos && fly.running() &&
         std::chrono::steady_clock::now() - start < 120s) {
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_NE(fly.output().find("graph up"), std::string::npos) << fly.output();
  std::this_thread::sleep_for(3s);  // arming, taking off
  ASSERT_TRUE(fly.running()) << fly.output();
  for (const char* topic : {"ground_truth", "health", "command", "clock"}) {
    const std::string text = read_text(dir + "/" + topic + ".csv");
    EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 1)
        << topic << ": on disk while omni-fly still flies";
  }
  fly.signal(signo);
  if (signo == SIGHUP) {
    // A terminal that goes away: the shell passes its SIGHUP on, then the session ends.
    std::this_thread::sleep_for(100ms);
    fly.signal(SIGHUP);
  }
  const auto code = fly.wait(90s);
  ASSERT_TRUE(code) << fly.output();
  EXPECT_EQ(*code, 128 + signo) << fly.output();
  const YAML::Node report = YAML::LoadFile(dir + "/report.json");
  EXPECT_FALSE(report["completed"].as<bool>());
  const std::string why =
      "interrupted by signal " + std::to_string(signo) + " (" + std::string(name) + ")";
  EXPECT_NE(report["failure"].as<std::string>().find(why), std::string::npos)
      << report["failure"].as<std::string>();
  for (const char* topic : {"ground_truth", "imu", "actuator_command", "hal_status", "health",
                            "command", "command_ack", "clock"}) {
    const std::string text = read_text(dir + "/" + topic + ".csv");
    const auto rows = std::count(text.begin(), text.end(), '\n');
    EXPECT_GT(rows, 1) << topic << ": a header and rows";
    EXPECT_TRUE(!text.empty() && text.back() == '\n') << topic << ": no row cut short";
  }
  // No one sends an external reference in this flight: its file is there, a header alone.
  const std::string external = read_text(dir + "/trajectory_setpoint.csv");
  EXPECT_EQ(std::count(external.begin(), external.end(), '\n'), 1) << external;
  EXPECT_TRUE(std::filesystem::exists(dir + "/launch.log"));
  EXPECT_TRUE(fly.group_gone());
}

TEST(FlySquare, AnInterruptedFlightKeepsItsRecordingAndSaysWhy) {
  interrupt_a_flight(SIGINT, "SIGINT");
}

TEST(FlySquare, AHangupEndsAFlightAsCtrlCDoes) {
  interrupt_a_flight(SIGHUP, "SIGHUP");
}

// A failsafe ends a mission for good: a mocap outage of 0.6 s in the square (under the
// estimator's 1 s to LOST) holds the vehicle once its estimate has been DEGRADED for 0.2 s.
// omni-fly waited for the mission's end until --timeout-s, recording a hover, and said only "did
// not complete". It now stops at once and names the failsafe.
TEST(FlySquare, AMissionCutShortByAFailsafeEndsTheFlightAtOnceNamingIt) {
  const std::string scenario =
      write_file("fly-outage.yaml", "mocap:\n  dropouts: [{t0_s: 14.0, t1_s: 14.6}]\n");
  const Flight f = fly("cut-short", {"--scenario", scenario});
  ASSERT_TRUE(f.report) << explain(f);
  ASSERT_TRUE(f.run.exit_code) << explain(f);
  EXPECT_EQ(*f.run.exit_code, 1) << explain(f);
  EXPECT_FALSE(f.report["completed"].as<bool>());
  EXPECT_FALSE(f.report["crashed"].as<bool>()) << explain(f);
  const std::string why = f.report["failure"].as<std::string>();
  EXPECT_NE(why.find("the mission did not complete (flight mode 3, controller failsafe 1)"),
            std::string::npos)
      << why;
  // The square's mission starts about 7 s in: stopped soon after the outage, not at the timeout.
  EXPECT_LT(num(f, "sim_time_s"), 20.0) << why;
}

// omni-fly's own limit is named as the reason: before, the step it cut short said "no answer", as
// if a service had not answered.
TEST(FlySquare, AFlightOutOfTimeSaysItWasItsTimeout) {
  Flight f;
  f.dir = ::testing::TempDir() + "/fly-timeout";
  std::filesystem::remove_all(f.dir);
  f.run = run({OMNI_BIN_FLY, "--domain", std::to_string(test_domain()), "--out", f.dir,
               "--no-plots", "--timeout-s", "10"},
              120s);
  f.report = YAML::LoadFile(f.dir + "/report.json");
  ASSERT_TRUE(f.report) << explain(f);
  ASSERT_TRUE(f.run.exit_code) << explain(f);
  EXPECT_EQ(*f.run.exit_code, 1) << explain(f);
  EXPECT_EQ(f.report["failure"].as<std::string>().rfind("timeout: --timeout-s 10 ran out (at: ", 0),
            0u)
      << f.report["failure"].as<std::string>();
}

// A scenario file hal-sim refuses takes the graph down before the flight; the reason names the
// field on omni-fly's own output, not only in launch.log.
TEST(FlySquare, AScenarioTheHalRefusesIsNamedInTheFlightsReason) {
  const std::string scenario =
      write_file("fly-bad-scenario.yaml", "mocap:\n  dropout_probability: 2.0\n");
  const Flight f = fly("bad-scenario", {"--scenario", scenario});
  ASSERT_TRUE(f.report) << explain(f);
  EXPECT_FALSE(f.report["completed"].as<bool>());
  const std::string why = f.report["failure"].as<std::string>();
  EXPECT_NE(why.find("omni-launch exited with"), std::string::npos) << why;
  EXPECT_NE(why.find("dropout_probability"), std::string::npos) << why << "\n" << explain(f);
  EXPECT_NE(f.run.output.find("dropout_probability"), std::string::npos) << f.run.output;
}

// An --out that cannot even be looked at is a clear error, not an abort.
TEST(FlySquare, AnOutDirectoryThatCannotBeReadIsAClearError) {
  const std::string loop = ::testing::TempDir() + "/fly-loop";
  std::filesystem::remove(loop);
  std::filesystem::create_symlink(loop, loop);
  const RunResult r =
      run({OMNI_BIN_FLY, "--domain", std::to_string(test_domain()), "--out", loop + "/x"}, 30s);
  std::filesystem::remove(loop);
  ASSERT_TRUE(r.exit_code) << r.output;
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("omni-fly: --out " + loop + "/x: "), std::string::npos) << r.output;
}

// Nothing the user recorded is lost: a second flight into the first one's directory is refused
// before it opens a file there.
TEST(FlySquare, AFlightIntoADirectoryThatHoldsOneIsRefused) {
  const std::string dir = ::testing::TempDir() + "/fly-kept";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* f : {"report.json", "ground_truth.csv"}) {
    std::FILE* out = std::fopen((dir + "/" + f).c_str(), "w");
    std::fputs("the first flight\n", out);
    std::fclose(out);
  }
  const RunResult r =
      run({OMNI_BIN_FLY, "--domain", std::to_string(test_domain()), "--out", dir}, 30s);
  ASSERT_TRUE(r.exit_code) << r.output;
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out " + dir + " already holds a flight"), std::string::npos)
      << r.output;
  EXPECT_EQ(read_text(dir + "/ground_truth.csv"), "the first flight\n");
  EXPECT_EQ(read_text(dir + "/report.json"), "the first flight\n");
  EXPECT_EQ(r.output.find("graph up"), std::string::npos) << "nothing was launched";
}

// The mission's path travels in a command's text (128 characters): a longer one would reach the
// controller cut short, after the take-off. It is refused before anything starts.
TEST(FlySquare, AMissionPathTooLongForACommandIsRefusedBeforeTheFlight) {
  std::string deep = ::testing::TempDir() + "/fly-long-path";
  while (deep.size() < 140) deep += "/a-directory-with-a-long-name";
  std::filesystem::create_directories(deep);
  const std::string mission = deep + "/square.yaml";
  std::filesystem::copy_file(std::string(OMNI_SOURCE_DIR) + "/deploy/missions/square.yaml", mission,
                             std::filesystem::copy_options::overwrite_existing);
  const RunResult r = run({OMNI_BIN_FLY, "--domain", std::to_string(test_domain()), "--out",
                           ::testing::TempDir() + "/fly-long", "--mission", mission},
                          30s);
  ASSERT_TRUE(r.exit_code) << r.output;
  EXPECT_EQ(*r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--mission: the absolute path"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("graph up"), std::string::npos) << "nothing was launched";
}

}  // namespace
}  // namespace omni::test
