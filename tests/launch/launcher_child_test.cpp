// What omni-fly says when the graph it launched went down: the cause from the launcher's log.
#include "omni/launch/launcher_child.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace omni::launch {
namespace {

// An attached LauncherChild starts nothing and only keeps the log; the lines are written beside it
// as the launcher would have written them.
std::string failure_of(const std::string& name, const std::string& log) {
  const std::string path = ::testing::TempDir() + "/launcher-child-" + name + ".log";
  LauncherChild child("", {}, path);
  std::ofstream(path, std::ios::app) << log;
  return child.failure_line();
}

TEST(LauncherChild, TheFailureIsTheRefusalOfTheServiceTheLaunchersErrorNames) {
  const std::string log =
      "2026-12-18 00:50:04.453 [launch] [info] started estimator (pid 7)\n"
      "[estimator] omni-estimator: an earlier service's word, not the cause\n"
      "[hal-sim] 2026-12-18 00:50:04.701 [hal-sim] [info] pid 9 on fastdds domain 100\n"
      "[hal-sim] omni-hal-sim: /tmp/s.yaml: mocap.dropout_probability: must be within [0, 1]\n"
      "2026-12-18 00:50:04.813 [launch] [error] bring-up failed: hal-sim (pid 9) ended before it "
      "was healthy, exit code 2\n"
      "[controller] omni-controller: still not stopped 5.0 s after its stop began\n";
  EXPECT_EQ(
      failure_of("refusal", log),
      "[hal-sim] omni-hal-sim: /tmp/s.yaml: mocap.dropout_probability: must be within [0, 1]");
}

// A service that said nothing of its own (killed, or failing later): the launcher's error itself,
// and never a line of that shape written as the graph went down after it.
TEST(LauncherChild, WithoutARefusalTheFailureIsTheLaunchersFirstError) {
  const std::string error =
      "2026-12-18 00:50:04.813 [launch] [error] bring-up failed: controller (pid 8) did not "
      "report healthy within 10 s (health_timeout_s)";
  const std::string log = "[hal-sim] 2026-12-18 [hal-sim] [info] up\n" + error +
                          "\n[controller] omni-controller: still not stopped 5.0 s after its stop "
                          "began\n2026-12-18 [launch] [error] a later one\n";
  EXPECT_EQ(failure_of("error", log), error);
  EXPECT_EQ(failure_of("none", "[hal-sim] 2026-12-18 [hal-sim] [info] up\n"), "");
}

}  // namespace
}  // namespace omni::launch
