#include "omni/launch/restart_tracker.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace omni::launch {
namespace {

constexpr ExitStatus kClean{0, 0};
constexpr ExitStatus kCrashed{0, 9};
constexpr ExitStatus kFailed{1, 0};

TEST(RestartTracker, NeverRestartsNothing) {
  RestartTracker t(RestartPolicy::kNever, {}, -1);
  EXPECT_FALSE(t.on_exit(kCrashed, 1.0));
  EXPECT_FALSE(t.on_exit(kClean, 1.0));
  EXPECT_EQ(t.restarts(), 0);
}

TEST(RestartTracker, OnFailureRestartsCrashesAndErrorsButNotACleanStop) {
  RestartTracker t(RestartPolicy::kOnFailure, {}, -1);
  EXPECT_TRUE(t.on_exit(kCrashed, 1.0));
  EXPECT_TRUE(t.on_exit(kFailed, 1.0));
  EXPECT_FALSE(t.on_exit(kClean, 1.0));
  EXPECT_EQ(t.restarts(), 2);
}

// An operator's SIGTERM to a HAL being swapped out, its middleware teardown hung, its stop deadline
// ended it: restarted, it came back beside the HAL swapped in (HalSwap, in CI).
TEST(RestartTracker, OnFailureLeavesDownAStopAskedForThatRanLate) {
  RestartTracker t(RestartPolicy::kOnFailure, {}, -1);
  const ExitStatus late{kStoppedLateExitCode, 0};
  EXPECT_TRUE(late.failed()) << "still reported as no clean stop";
  EXPECT_TRUE(late.stopped_late());
  EXPECT_FALSE(t.on_exit(late, 1.0));
  EXPECT_FALSE((ExitStatus{0, kStoppedLateExitCode}).stopped_late())
      << "signal 124 is no such exit";
  RestartTracker always(RestartPolicy::kAlways, {}, -1);
  EXPECT_TRUE(always.on_exit(late, 1.0));
}

TEST(RestartTracker, AnotherProgramsExitCode124IsAFailureOfItsOwn) {
  RestartTracker t(RestartPolicy::kOnFailure, {}, -1);
  ExitStatus agent{kStoppedLateExitCode, 0};
  agent.has_stop_deadline = false;  // timeout(1)'s code, or an agent's error
  EXPECT_FALSE(agent.stopped_late());
  EXPECT_TRUE(t.on_exit(agent, 1.0));
}

// A SIGTERM that comes before a service has its handlers in (its start-up) kills it by the signal,
// where a moment later it would have exited 0: both are a stop asked for, as systemd counts them.
TEST(RestartTracker, OnFailureLeavesDownAProcessKilledByASignalThatAsksItToStop) {
  RestartTracker t(RestartPolicy::kOnFailure, {}, -1);
  for (const int signal : {SIGTERM, SIGINT, SIGHUP}) {
    const ExitStatus asked{0, signal};
    EXPECT_TRUE(asked.failed());
    EXPECT_TRUE(asked.asked_to_stop()) << signal;
    EXPECT_FALSE(t.on_exit(asked, 1.0)) << signal;
  }
  for (const int signal : {SIGKILL, SIGSEGV, SIGABRT, SIGPIPE}) {
    EXPECT_FALSE((ExitStatus{0, signal}).asked_to_stop()) << signal;
    EXPECT_TRUE(t.on_exit(ExitStatus{0, signal}, 1.0)) << signal;
  }
  RestartTracker always(RestartPolicy::kAlways, {}, -1);
  EXPECT_TRUE(always.on_exit(ExitStatus{0, SIGTERM}, 1.0));
}

TEST(RestartTracker, AlwaysRestartsACleanStopToo) {
  RestartTracker t(RestartPolicy::kAlways, {}, -1);
  EXPECT_TRUE(t.on_exit(kClean, 1.0));
  EXPECT_EQ(t.restarts(), 1);
}

TEST(RestartTracker, BackoffDoublesUpToItsCap) {
  RestartTracker t(RestartPolicy::kAlways, Backoff{0.5, 3.0, 30.0}, -1);
  std::vector<double> delays;
  for (int i = 0; i < 5; ++i) delays.push_back(*t.on_exit(kCrashed, 0.1));
  EXPECT_EQ(delays, (std::vector<double>{0.5, 1.0, 2.0, 3.0, 3.0}));
}

TEST(RestartTracker, AStableRunStartsTheBackoffOver) {
  RestartTracker t(RestartPolicy::kAlways, Backoff{0.5, 10.0, 30.0}, -1);
  t.on_exit(kCrashed, 0.1);
  t.on_exit(kCrashed, 0.1);
  EXPECT_DOUBLE_EQ(*t.on_exit(kCrashed, 0.1), 2.0);
  EXPECT_DOUBLE_EQ(*t.on_exit(kCrashed, 31.0), 0.5);
  EXPECT_EQ(t.restarts(), 4);  // the count itself never resets: health reports it
}

TEST(RestartTracker, MaxRestartsIsALimit) {
  RestartTracker t(RestartPolicy::kAlways, {}, 2);
  EXPECT_TRUE(t.on_exit(kCrashed, 0.1));
  EXPECT_TRUE(t.on_exit(kCrashed, 0.1));
  EXPECT_FALSE(t.limit_reached());
  EXPECT_FALSE(t.on_exit(kCrashed, 0.1));
  EXPECT_TRUE(t.limit_reached());
  EXPECT_EQ(t.restarts(), 2);
}

}  // namespace
}  // namespace omni::launch
