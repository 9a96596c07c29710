#include "omni/hal_sim/sensors/frame_clock.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace omni::hal_sim {
namespace {

TEST(FrameClock, AccumulatedMillisecondStepsHitEveryKilohertzSlot) {
  FrameClock clock(1000.0);
  double t_s = 0.0;
  std::int64_t slot = -1;
  for (int k = 0; k < 100'000; ++k) {
    ASSERT_TRUE(clock.due(t_s, slot)) << "step " << k;
    ASSERT_EQ(slot, k);
    t_s += 0.001;  // drifts off the exact grid by rounding, as a physics loop does
  }
}

TEST(FrameClock, SlowerRateOnFinerStepsAveragesTheRate) {
  FrameClock clock(120.0);
  std::vector<int> due_steps;
  std::int64_t slot = 0;
  for (int k = 0; k < 1000; ++k) {
    if (clock.due(k * 0.001, slot)) due_steps.push_back(k);
  }
  ASSERT_EQ(due_steps.size(), 120u);
  for (std::size_t i = 1; i < due_steps.size(); ++i) {
    const int gap_ms = due_steps[i] - due_steps[i - 1];
    EXPECT_TRUE(gap_ms == 8 || gap_ms == 9) << gap_ms;
  }
}

TEST(FrameClock, StartsAtTheFirstSlotReachedAndSkipsSlotsACoarseCallerStepsOver) {
  FrameClock late(120.0);
  std::int64_t slot = -1;
  EXPECT_FALSE(late.due(0.004, slot));  // slot 0 (t = 0) was before the first call
  EXPECT_TRUE(late.due(0.009, slot));
  EXPECT_EQ(slot, 1);

  FrameClock coarse(1000.0);
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(coarse.due(k * 0.010, slot));
    EXPECT_EQ(slot, 10 * k);
  }
}

}  // namespace
}  // namespace omni::hal_sim
