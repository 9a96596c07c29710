#include "omni/bus/executor.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace omni::bus {
namespace {

using namespace std::chrono_literals;

TEST(Executor, DrainsSourcesInTheOrderTheyBecameReady) {
  Executor ex;
  std::vector<int> order;
  const auto a = ex.add_source([&] { order.push_back(0); });
  const auto b = ex.add_source([&] { order.push_back(1); });
  const auto c = ex.add_source([&] { order.push_back(2); });
  ex.notify(c);
  ex.notify(a);
  ex.notify(b);
  ex.spin_once(0ms);
  EXPECT_EQ(order, (std::vector<int>{2, 0, 1}));
}

TEST(Executor, RepeatedNotificationsBeforeADrainCoalesce) {
  Executor ex;
  int drains = 0;
  const auto a = ex.add_source([&] { ++drains; });
  for (int i = 0; i < 10; ++i) ex.notify(a);
  ex.spin_once(0ms);
  EXPECT_EQ(drains, 1);
  ex.spin_once(0ms);
  EXPECT_EQ(drains, 1) << "nothing new was notified";
}

TEST(Executor, ANotificationDuringADrainIsServedNextRound) {
  Executor ex;
  int drains = 0;
  Executor::SourceId a = 0;
  a = ex.add_source([&] {
    if (++drains == 1) ex.notify(a);  // a sample landing while we drain
  });
  ex.notify(a);
  ex.spin_once(0ms);
  ex.spin_once(0ms);
  EXPECT_EQ(drains, 2);
}

class ExecutorModes : public ::testing::TestWithParam<Executor::Dispatch> {};

TEST_P(ExecutorModes, CallbacksFromManyThreadsNeverOverlapAndRunOnlyWhileSpinning) {
  Executor ex(GetParam());
  std::atomic<bool> spinning{false};
  std::atomic<int> outside_spin{0};
  std::atomic<int> inside{0};
  std::atomic<int> overlaps{0};
  std::atomic<long> total{0};
  const auto spin_thread = std::this_thread::get_id();
  std::atomic<int> wrong_thread{0};
  std::vector<Executor::SourceId> ids;
  for (int s = 0; s < 4; ++s) {
    ids.push_back(ex.add_source([&] {
      if (inside.fetch_add(1) != 0) ++overlaps;
      if (std::this_thread::get_id() != spin_thread) ++wrong_thread;
      if (!spinning) ++outside_spin;
      std::this_thread::sleep_for(10us);
      ++total;
      inside.fetch_sub(1);
    }));
  }
  std::atomic<bool> run{true};
  std::vector<std::thread> producers;
  for (int s = 0; s < 4; ++s) {
    producers.emplace_back([&, s] {
      while (run) {
        ex.notify(ids[static_cast<std::size_t>(s)]);
        std::this_thread::sleep_for(20us);  // two cores: leave the spinning thread some
      }
    });
  }
  const auto end = std::chrono::steady_clock::now() + 200ms;
  for (int round = 0; std::chrono::steady_clock::now() < end; ++round) {
    spinning = true;
    ex.spin_once(5ms);
    spinning = false;
    // Now and then, notifications arrive while nobody spins.
    if (round % 8 == 0) std::this_thread::sleep_for(1ms);
  }
  run = false;
  for (auto& t : producers) t.join();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(outside_spin.load(), 0);
  EXPECT_GT(total.load(), 20);
  if (GetParam() == Executor::Dispatch::kSpinThread) {
    EXPECT_EQ(wrong_thread.load(), 0);
  }
}

TEST(Executor, InlineDispatchRunsOnTheNotifyingThreadWhileTheSpinnerIsParked) {
  Executor ex(Executor::Dispatch::kInline);
  std::atomic<std::thread::id> ran_on{};
  std::atomic<int> runs{0};
  const auto a = ex.add_source([&] {
    ran_on = std::this_thread::get_id();
    ++runs;
  });
  // Whether the spinner is parked yet is up to the scheduler; a few tries
  // make the inline path all but certain even on a loaded machine.
  int inline_runs = 0;
  for (int attempt = 0; attempt < 10 && inline_runs == 0; ++attempt) {
    std::thread::id notifier;
    std::thread t([&] {
      notifier = std::this_thread::get_id();
      std::this_thread::sleep_for(100ms);
      ex.notify(a);
    });
    const int before = runs;
    const auto start = std::chrono::steady_clock::now();
    while (runs == before && std::chrono::steady_clock::now() - start < 5s) ex.spin_once(300ms);
    t.join();
    ASSERT_EQ(runs, before + 1);
    if (ran_on.load() == notifier) ++inline_runs;
  }
  EXPECT_GT(inline_runs, 0) << "the callback never ran on the notifying thread";
}

// A callback that throws while run inline on a DDS thread: nothing there would catch it, and the
// process would end without the service's own handler (which reports SERVICE_ERROR in health)
// ever running. The spinner rethrows it, and the executor is still usable.
TEST(Executor, AnExceptionThrownInlineReachesTheSpinnerNotTheNotifyingThread) {
  Executor ex(Executor::Dispatch::kInline);
  std::atomic<int> runs{0};
  std::atomic<bool> ran_inline{false};
  std::thread::id spinner = std::this_thread::get_id();
  const auto a = ex.add_source([&] {
    ++runs;
    if (std::this_thread::get_id() != spinner) ran_inline = true;
    throw std::runtime_error("bad sample");
  });
  for (int attempt = 0; attempt < 10 && !ran_inline; ++attempt) {
    std::thread t([&] {
      std::this_thread::sleep_for(100ms);
      ex.notify(a);
    });
    const int before = runs;
    bool thrown = false;
    const auto start = std::chrono::steady_clock::now();
    while (!thrown && std::chrono::steady_clock::now() - start < 5s) {
      try {
        ex.spin_once(300ms);
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "bad sample");
        thrown = true;
      }
    }
    t.join();
    ASSERT_TRUE(thrown);
    ASSERT_EQ(runs, before + 1);
  }
  EXPECT_TRUE(ran_inline) << "the callback never ran on the notifying thread";
  int b_runs = 0;
  const auto b = ex.add_source([&] { ++b_runs; });
  ex.notify(b);
  ex.spin_once(10ms);
  EXPECT_EQ(b_runs, 1) << "the executor goes on";
}

INSTANTIATE_TEST_SUITE_P(Dispatch, ExecutorModes,
                         ::testing::Values(Executor::Dispatch::kInline,
                                           Executor::Dispatch::kSpinThread),
                         [](const auto& info) {
                           return info.param == Executor::Dispatch::kInline ? "inline"
                                                                            : "spin_thread";
                         });

TEST(Executor, ANotificationFromInsideACallbackIsQueuedNotNested) {
  Executor ex;
  int depth = 0;
  int max_depth = 0;
  int b_runs = 0;
  Executor::SourceId b = 0;
  const auto a = ex.add_source([&] {
    ++depth;
    max_depth = std::max(max_depth, depth);
    ex.notify(b);  // as a synchronous in-process delivery would
    --depth;
  });
  b = ex.add_source([&] {
    ++depth;
    max_depth = std::max(max_depth, depth);
    ++b_runs;
    --depth;
  });
  std::thread t([&] {
    std::this_thread::sleep_for(20ms);
    ex.notify(a);
  });
  const auto end = std::chrono::steady_clock::now() + 300ms;
  while (std::chrono::steady_clock::now() < end && b_runs == 0) ex.spin_once(50ms);
  t.join();
  EXPECT_EQ(b_runs, 1);
  EXPECT_EQ(max_depth, 1);
}

TEST(Executor, NotifyFromAnotherThreadWakesAWaitingSpin) {
  Executor ex(Executor::Dispatch::kSpinThread);
  bool served = false;
  const auto a = ex.add_source([&] { served = true; });
  std::thread t([&] {
    std::this_thread::sleep_for(20ms);
    ex.notify(a);
  });
  const auto start = std::chrono::steady_clock::now();
  while (!served && std::chrono::steady_clock::now() - start < 2s) ex.spin_once(1s);
  t.join();
  EXPECT_TRUE(served);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 900ms)
      << "the wake-up did not interrupt poll";
}

TEST(Executor, TimersFireAtTheirPeriodAndInterleaveWithSources) {
  Executor ex;
  int fast = 0;
  int slow = 0;
  ex.add_timer(10ms, [&] { ++fast; });
  ex.add_timer(50ms, [&] { ++slow; });
  const auto end = std::chrono::steady_clock::now() + 205ms;
  while (std::chrono::steady_clock::now() < end)
    ex.spin_once(end - std::chrono::steady_clock::now());
  EXPECT_GE(fast, 8);  // a loaded machine may lose a few periods, never gain
  EXPECT_LE(fast, 21);
  EXPECT_GE(slow, 2);
  EXPECT_LE(slow, 4);
}

// hal-sim starts its wall clock, then builds more before spinning: its step timer must tick on
// that clock's grid, not one period after the first spin.
TEST(Executor, AnchoredTimersTickOnTheAnchorsGridNotFromTheFirstSpin) {
  Executor ex;
  std::chrono::steady_clock::time_point fired{};
  ex.add_timer(200ms, [&] {
    if (fired == std::chrono::steady_clock::time_point{}) fired = std::chrono::steady_clock::now();
  });
  const auto t0 = std::chrono::steady_clock::now();
  ex.anchor_timers(t0);
  std::this_thread::sleep_for(120ms);  // the set-up between the anchor and the first spin
  const auto spin_start = std::chrono::steady_clock::now();
  while (fired == std::chrono::steady_clock::time_point{} &&
         std::chrono::steady_clock::now() - spin_start < 2s) {
    ex.spin_once(300ms);
  }
  ASSERT_NE(fired, std::chrono::steady_clock::time_point{});
  EXPECT_GE(fired - t0, 200ms) << "never early";
  // Counted from the first spin it would fire 320 ms after the anchor; the 100 ms between is
  // room for a loaded machine.
  EXPECT_LT(fired - t0, 300ms);
}

TEST(Executor, StopFromAnotherThreadEndsSpin) {
  Executor ex;
  std::thread t([&] {
    std::this_thread::sleep_for(30ms);
    ex.stop();
  });
  const auto start = std::chrono::steady_clock::now();
  ex.spin();
  t.join();
  EXPECT_TRUE(ex.stopped());
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1s);
  EXPECT_FALSE(ex.spin_once(0ms));
}

TEST(Executor, RejectsANonPositiveTimerPeriod) {
  Executor ex;
  EXPECT_THROW(ex.add_timer(0ms, [] {}), std::invalid_argument);
}

}  // namespace
}  // namespace omni::bus
