// msg::ClockHandover: a new clock is taken only after a run of its samples with none of the
// followed clock among them.
#include "omni/msg/clock_handover.hpp"

#include <gtest/gtest.h>

namespace omni::msg {
namespace {

using V = ClockHandover::Verdict;

TEST(ClockHandover, ANewClockIsTakenAfterItsRunAlone) {
  ClockHandover h(3);
  EXPECT_EQ(h.judge(1, 1), V::kFollowed);
  EXPECT_EQ(h.judge(1, 2), V::kWaiting);
  EXPECT_EQ(h.judge(1, 2), V::kWaiting);
  EXPECT_EQ(h.judge(1, 2), V::kTakeOver);
  // The caller now follows 2; the run starts over for whatever comes next.
  EXPECT_EQ(h.judge(2, 1), V::kWaiting);
}

TEST(ClockHandover, TwoInterleavedClocksNeverHandOver) {
  ClockHandover h(3);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(h.judge(1, 2), V::kWaiting) << i;
    EXPECT_EQ(h.judge(1, 2), V::kWaiting) << i;
    EXPECT_EQ(h.judge(1, 1), V::kFollowed) << i;
  }
}

TEST(ClockHandover, ARunCountsOneClockOnly) {
  ClockHandover h(3);
  EXPECT_EQ(h.judge(1, 2), V::kWaiting);
  EXPECT_EQ(h.judge(1, 2), V::kWaiting);
  EXPECT_EQ(h.judge(1, 3), V::kWaiting) << "a third clock starts its own run";
  EXPECT_EQ(h.judge(1, 3), V::kWaiting);
  EXPECT_EQ(h.judge(1, 3), V::kTakeOver);
}

TEST(ClockHandover, ARunOfNoneIsOne) {
  ClockHandover h(0);
  EXPECT_EQ(h.needed(), 1u);
  EXPECT_EQ(h.judge(1, 2), V::kTakeOver);
}

}  // namespace
}  // namespace omni::msg
