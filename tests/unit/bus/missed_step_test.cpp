// msg::MissedStep: a lockstep stage answers another source's sample only once the followed source
// has missed a step the HAL gave up on.
#include "omni/msg/missed_step.hpp"

#include <gtest/gtest.h>

namespace omni::msg {
namespace {

TEST(MissedStep, TwoLiveSourcesInEitherOrderAreNeverAnswered) {
  MissedStep m;
  m.followed(1);
  // F1 X1 X2 F2 X3 F3 F4 X4: the other's samples of two steps in a row with none of the
  // followed one's between are still no missed step, as the followed one answered the first.
  EXPECT_FALSE(m.other(1));
  EXPECT_FALSE(m.other(2));
  m.followed(2);
  EXPECT_FALSE(m.other(3));
  m.followed(3);
  m.followed(4);
  EXPECT_FALSE(m.other(4));
  EXPECT_FALSE(m.other(4)) << "said again";
}

TEST(MissedStep, AStepTheFollowedSourceNeverAnsweredAndTheHalLeftIsMissed) {
  MissedStep m;
  m.followed(10);
  EXPECT_FALSE(m.other(11)) << "the followed one may still come";
  EXPECT_FALSE(m.other(11)) << "said again before the HAL's step timeout";
  EXPECT_TRUE(m.other(12)) << "the HAL gave step 11 up";
  EXPECT_TRUE(m.other(13));
  EXPECT_TRUE(m.other(13)) << "and its repeats";
  m.followed(14);
  EXPECT_FALSE(m.other(14)) << "back, the followed one is answered alone again";
  EXPECT_FALSE(m.other(15));
}

}  // namespace
}  // namespace omni::msg
