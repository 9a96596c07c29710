// The graph's omni square through omni-hal-px4 and the PX4 emulator (issue 8): omni-fly with
// deploy/graphs/px4-emulated.yaml flies it in lockstep, and the report holds the graph issue's
// bounds as the sim flight tests hold them (tests/integration/fly_test.cpp).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "domain_lease.hpp"
#include "process.hpp"

namespace omni::test {
namespace {

using namespace std::chrono_literals;

std::string tail(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  const std::string t = s.str();
  return t.size() > 20000 ? t.substr(t.size() - 20000) : t;
}

TEST(Px4EmulatedFlight, TheOmniSquareFliesThroughHalPx4) {
  const std::string dir = ::testing::TempDir() + "/fly-px4-emulated";
  std::filesystem::remove_all(dir);
  const RunResult r =
      run({OMNI_BIN_FLY, "--graph", OMNI_PX4_GRAPH, "--domain", std::to_string(test_domain()),
           "--out", dir, "--no-plots", "--timeout-s", "500",
           // The emulator is a test binary: omni-launch finds it beside this test's build.
           "--launch-arg=--bin-dir", std::string("--launch-arg=") + OMNI_EMULATOR_DIR},
          520s);
  YAML::Node report;
  try {
    report = YAML::LoadFile(dir + "/report.json");
  } catch (const std::exception&) {
  }
  const std::string why = r.output + "\n--- launch.log\n" + tail(dir + "/launch.log");
  ASSERT_TRUE(report) << why;
  ASSERT_TRUE(report["completed"].as<bool>()) << why;
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_FALSE(report["crashed"].as<bool>());
  EXPECT_TRUE(report["lockstep"].as<bool>());
  EXPECT_LE(report["attitude"]["max_abs_roll_deg"].as<double>(), 1.0) << why;
  EXPECT_LE(report["attitude"]["max_abs_pitch_deg"].as<double>(), 1.0);
  // The graph issue's bound, as the sim flights hold it.
  EXPECT_LE(report["tracking"]["pos_rms_m"].as<double>(), 0.03) << why;
  // ground_truth at the emulator's 250 Hz step over a mission of several seconds.
  EXPECT_GT(report["tracking"]["samples"].as<double>(), 1000);
  // hal-px4 counts a SensorCombined it could not answer before the next one as missed, so the
  // count follows the machine's load: a few when alone, 345 of ~7000 in a CI run beside
  // another flight (issue 8's note). Bounded at a tenth of the steps: a broken pairing
  // misses nearly all of them.
  const double missed = report["missed_steps"].as<double>();
  RecordProperty("missed_steps", std::to_string(missed));
  EXPECT_LE(missed, 0.1 * report["tracking"]["samples"].as<double>());
  RecordProperty("pos_rms_m", report["tracking"]["pos_rms_m"].as<std::string>());
  RecordProperty("wall_time_s", report["wall_time_s"].as<std::string>());
}

}  // namespace
}  // namespace omni::test
