// msg::ClockHandover: a new clock is taken only after a run of its samples with none of the
// followed clock among them, long enough and wide enough by its stamps.
#include "omni/msg/clock_handover.hpp"

#include <gtest/gtest.h>

namespace omni::msg {
namespace {

using V = ClockHandover::Verdict;
constexpr std::uint64_t kMs = 1'000'000;

TEST(ClockHandover, ANewClockIsTakenAfterItsRunAlone) {
  ClockHandover h(3, 0);
  EXPECT_EQ(h.judge(1, 1, 0), V::kFollowed);
  EXPECT_EQ(h.judge(1, 2, 0), V::kWaiting);
  EXPECT_EQ(h.judge(1, 2, 1), V::kWaiting);
  EXPECT_EQ(h.judge(1, 2, 2), V::kTakeOver);
  EXPECT_EQ(h.judge(1, 2, 3), V::kTakeOver) << "until the caller follows it";
  EXPECT_EQ(h.judge(2, 2, 4), V::kFollowed);
  EXPECT_EQ(h.judge(2, 1, 5), V::kWaiting) << "and the run starts over";
}

TEST(ClockHandover, TwoInterleavedClocksNeverHandOver) {
  ClockHandover h(3, 0);
  for (std::uint64_t i = 0; i < 100; ++i) {
    EXPECT_EQ(h.judge(1, 2, 3 * i), V::kWaiting) << i;
    EXPECT_EQ(h.judge(1, 2, 3 * i + 1), V::kWaiting) << i;
    EXPECT_EQ(h.judge(1, 1, 3 * i + 2), V::kFollowed) << i;
  }
}

// A burst of the other clock's samples while the followed HAL stands still is long but narrow.
TEST(ClockHandover, ARunMustBeWideByItsOwnStamps) {
  ClockHandover h(3, 250 * kMs);
  for (std::uint64_t k = 1; k <= 100; ++k) EXPECT_EQ(h.judge(1, 2, k * kMs), V::kWaiting) << k;
  EXPECT_EQ(h.judge(1, 1, 0), V::kFollowed);
  for (std::uint64_t k = 1; k <= 250; ++k) EXPECT_EQ(h.judge(1, 2, k * kMs), V::kWaiting) << k;
  EXPECT_EQ(h.judge(1, 2, 251 * kMs), V::kTakeOver);
  ClockHandover back(1, 250 * kMs);
  back.judge(1, 2, 500 * kMs);
  EXPECT_EQ(back.judge(1, 2, 100 * kMs), V::kWaiting) << "a stamp going back spans nothing";
  // Stamp 0 is none yet: the width counts from the first stamp there is.
  ClockHandover unstamped(3, 250 * kMs);
  EXPECT_EQ(unstamped.judge(1, 2, 0), V::kWaiting);
  EXPECT_EQ(unstamped.judge(1, 2, 300 * kMs), V::kWaiting);
  EXPECT_EQ(unstamped.judge(1, 2, 400 * kMs), V::kWaiting) << "100 ms wide, not 400";
  EXPECT_EQ(unstamped.judge(1, 2, 550 * kMs), V::kTakeOver);
}

TEST(ClockHandover, ARunCountsOneClockOnly) {
  ClockHandover h(3, 0);
  EXPECT_EQ(h.judge(1, 2, 0), V::kWaiting);
  EXPECT_EQ(h.judge(1, 2, 1), V::kWaiting);
  EXPECT_EQ(h.judge(1, 3, 2), V::kWaiting) << "a third clock starts its own run";
  EXPECT_EQ(h.judge(1, 3, 3), V::kWaiting);
  EXPECT_EQ(h.judge(1, 3, 4), V::kTakeOver);
}

TEST(ClockHandover, ARunOfNoneIsOne) {
  ClockHandover h(0, 0);
  EXPECT_EQ(h.needed(), 1u);
  EXPECT_EQ(h.judge(1, 2, 0), V::kTakeOver);
}

}  // namespace
}  // namespace omni::msg
