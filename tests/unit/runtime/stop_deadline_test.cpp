#include "omni/runtime/stop_deadline.hpp"

#include <gtest/gtest.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace omni::runtime {
namespace {

using namespace std::chrono_literals;

// A shutdown fd of the test's own: the process's real one would stop every executor here.
class StopDeadlineTest : public ::testing::Test {
 protected:
  void SetUp() override { fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC); }
  void TearDown() override { ::close(fd_); }

  void signal_stop() {
    const std::uint64_t one = 1;
    ASSERT_EQ(::write(fd_, &one, sizeof one), static_cast<ssize_t>(sizeof one));
  }
  StopDeadline::Expiry recorder() {
    return [this](const std::string& why) {
      std::lock_guard lock(mutex_);
      expiries_.push_back(why);
    };
  }
  std::vector<std::string> expiries() {
    std::lock_guard lock(mutex_);
    return expiries_;
  }

  int fd_ = -1;
  std::mutex mutex_;
  std::vector<std::string> expiries_;
};

TEST_F(StopDeadlineTest, AProcessThatIsNeverAskedToStopIsNeverEnded) {
  {
    StopDeadline d("omni-test", 20ms, fd_, recorder());
    std::this_thread::sleep_for(150ms);
  }
  EXPECT_TRUE(expiries().empty());
}

TEST_F(StopDeadlineTest, AStopThatEndsWithinItsBudgetIsLeftAlone) {
  {
    StopDeadline d("omni-test", 500ms, fd_, recorder());
    signal_stop();
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(expiries().empty());
}

TEST_F(StopDeadlineTest, AStopThatHangsIsEndedOnceSayingWhereItWas) {
  const auto t0 = std::chrono::steady_clock::now();
  StopDeadline d("omni-test", 100ms, fd_, recorder());
  signal_stop();
  d.phase("tearing down the node");
  std::this_thread::sleep_for(400ms);
  const auto seen = expiries();
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_NE(seen[0].find("omni-test"), std::string::npos) << seen[0];
  EXPECT_NE(seen[0].find("tearing down the node"), std::string::npos) << seen[0];
  EXPECT_NE(seen[0].find("exit code 124"), std::string::npos) << seen[0];
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 100ms);
}

TEST_F(StopDeadlineTest, AStopTheProcessBeginsItselfIsBounded) {
  StopDeadline d("omni-test", 50ms, -1, recorder());
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(expiries().empty()) << "nothing began the stop yet";
  d.begin();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(expiries().size(), 1u);
}

TEST_F(StopDeadlineTest, BeginningAgainDoesNotRestartTheBudget) {
  StopDeadline d("omni-test", 150ms, fd_, recorder());
  signal_stop();
  // Beginning again keeps the clock from the first begin: a stop asked for twice is not
  // given twice the time.
  for (int i = 0; i < 4; ++i) {
    std::this_thread::sleep_for(50ms);
    d.begin();
  }
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(expiries().size(), 1u);
}

// A stop the process began itself (an unhandled error) that hung is a failure: restarted by an
// on-failure policy, as the error's own exit would have been.
TEST(StopDeadlineDeathTest, ByDefaultAHungStopEndsTheProcessWithItsOwnExitCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        StopDeadline d("omni-test", 20ms, -1);
        d.phase("tearing down the node");
        d.begin();
        std::this_thread::sleep_for(5s);
        ::_exit(0);
      },
      ::testing::ExitedWithCode(StopDeadline::kOwnStopExitCode),
      "omni-test: still not stopped.*tearing down the node.*exit code 1");
}

// A stop asked of it (its shutdown fd: a SIGTERM from anyone) that hung ended with timeout(1)'s
// code, which omni-launch's on-failure policy leaves down.
TEST(StopDeadlineDeathTest, AHungStopThatWasAskedForEndsWithTheStoppedLateCode) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        const int fd = ::eventfd(0, EFD_CLOEXEC);
        StopDeadline d("omni-test", 20ms, fd);
        const std::uint64_t one = 1;
        [[maybe_unused]] const ssize_t n = ::write(fd, &one, sizeof one);
        d.begin();  // as ServiceMain does once its spin returns
        std::this_thread::sleep_for(5s);
        ::_exit(0);
      },
      ::testing::ExitedWithCode(StopDeadline::kExitCode), "exit code 124");
}

// Past the service's own teardown (ServiceMain, and with it this object, gone), exit() still
// runs static destructors, the middleware's among them: a begun stop is watched to the end.
TEST(StopDeadlineDeathTest, ABegunStopIsWatchedAfterTheDeadlineItselfIsGone) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        {
          StopDeadline d("omni-test", 50ms, -1);
          d.begin();
        }
        std::this_thread::sleep_for(5s);
        ::_exit(0);
      },
      ::testing::ExitedWithCode(StopDeadline::kOwnStopExitCode),
      "exiting, after the service's own teardown");
}

TEST(StopBudget, IsFourFifthsOfTheSupervisorsTimeoutAndFourSecondsWithoutOne) {
  EXPECT_EQ(stop_budget_from_env(nullptr), 4000ms);
  EXPECT_EQ(stop_budget_from_env("5"), 4000ms);
  EXPECT_EQ(stop_budget_from_env("12.5"), 10000ms);
  EXPECT_EQ(stop_budget_from_env("0.1"), 80ms);
}

TEST(StopBudget, AValueThatIsNotSecondsIsRefusedNamingTheVariable) {
  for (const char* bad : {"", "abc", "5s", "nan", "inf", "-1", "0", "601"}) {
    try {
      stop_budget_from_env(bad);
      ADD_FAILURE() << "'" << bad << "' was taken";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("OMNI_STOP_TIMEOUT_S"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace omni::runtime
