// msg::MissedStep and msg::SourceFollower: a lockstep stage answers another source's sample only
// once the followed source has missed a step the HAL gave up on.
#include "omni/msg/missed_step.hpp"
#include "omni/msg/source_follower.hpp"

#include <gtest/gtest.h>

namespace omni::msg {
namespace {

constexpr std::uint32_t kClock = 7;

TEST(MissedStep, TwoLiveSourcesInEitherOrderAreNeverAnswered) {
  MissedStep m;
  m.followed(kClock, 1);
  // F1 X1 X2 F2 X3 F3 F4 X4: the other's samples of two steps in a row with none of the
  // followed one's between are still no missed step, as the followed one answered the first.
  EXPECT_FALSE(m.other(kClock, 1));
  EXPECT_FALSE(m.other(kClock, 2));
  m.followed(kClock, 2);
  EXPECT_FALSE(m.other(kClock, 3));
  m.followed(kClock, 3);
  m.followed(kClock, 4);
  EXPECT_FALSE(m.other(kClock, 4));
  EXPECT_FALSE(m.other(kClock, 4)) << "said again";
}

TEST(MissedStep, AStepTheFollowedSourceNeverAnsweredAndTheHalLeftIsMissed) {
  MissedStep m;
  m.followed(kClock, 10);
  EXPECT_FALSE(m.other(kClock, 11)) << "the followed one may still come";
  EXPECT_FALSE(m.other(kClock, 11)) << "said again before the HAL's step timeout";
  EXPECT_TRUE(m.other(kClock, 12)) << "the HAL gave step 11 up";
  EXPECT_TRUE(m.other(kClock, 13));
  EXPECT_TRUE(m.other(kClock, 13)) << "and its repeats";
  m.followed(kClock, 14);
  EXPECT_FALSE(m.other(kClock, 14)) << "back, the followed one is answered alone again";
  EXPECT_FALSE(m.other(kClock, 15));
}

TEST(MissedStep, StampsOfAnotherClockAreNotComparedWithTheFollowedOnes) {
  MissedStep m;
  m.followed(kClock, 5'000'000);
  // A HAL swapped in starts its clock from zero: its steps are not "before" the followed source's
  // last one, and an unanswered step of the old clock is none of the new one's.
  EXPECT_FALSE(m.other(kClock, 5'000'001));
  EXPECT_FALSE(m.other(kClock + 1, 1'000)) << "the followed source may still answer it";
  EXPECT_TRUE(m.other(kClock + 1, 2'000)) << "the new HAL gave step 1000 up";
  m.followed(kClock + 1, 2'000);
  EXPECT_FALSE(m.other(kClock + 1, 2'000));
  EXPECT_FALSE(m.other(kClock + 1, 3'000));
}

TEST(MissedStep, AStaleSampleOfTheOldClockDoesNotForgetWhatTheFollowedSourceAnswered) {
  MissedStep m;
  m.followed(kClock + 1, 2'000);
  EXPECT_FALSE(m.other(kClock, 9'000'000)) << "the old HAL's last step, late";
  EXPECT_FALSE(m.other(kClock + 1, 2'000)) << "answered by the followed source";
  EXPECT_FALSE(m.other(kClock + 1, 3'000)) << "the followed source may still answer it";
  EXPECT_TRUE(m.other(kClock + 1, 4'000));
}

TEST(SourceFollower, FollowsTheFirstSourceAndTakesOverOnlyFromASilentOne) {
  SourceFollower f(3, 20);
  EXPECT_TRUE(f.follows(1, kClock, 10));
  EXPECT_EQ(f.source_id(), 1u);
  EXPECT_EQ(f.refused_source_id(), 0u);
  // Interleaved with the followed source, another never gets its run.
  for (std::uint64_t t = 11; t < 60; t += 2) {
    EXPECT_FALSE(f.follows(2, kClock, t));
    EXPECT_TRUE(f.follows(1, kClock, t + 1));
  }
  EXPECT_EQ(f.source_id(), 1u);
  EXPECT_EQ(f.refused_source_id(), 2u);
  // Alone, three samples 20 ns wide take it over.
  EXPECT_FALSE(f.follows(2, kClock, 100));
  EXPECT_FALSE(f.follows(2, kClock, 110));
  EXPECT_TRUE(f.follows(2, kClock, 120));
  EXPECT_EQ(f.source_id(), 2u);
  EXPECT_FALSE(f.follows(1, kClock, 121)) << "the old source is now the other one";
}

TEST(SourceFollower, ARefusedSampleIsAnsweredOnlyOnceTheFollowedSourceMissedAStep) {
  SourceFollower f(20, 1'000);
  ASSERT_TRUE(f.follows(1, kClock, 10));
  ASSERT_FALSE(f.follows(2, kClock, 10));
  EXPECT_FALSE(f.answer_refused(kClock, 10)) << "step 10 was answered by the followed source";
  ASSERT_FALSE(f.follows(2, kClock, 11));
  EXPECT_FALSE(f.answer_refused(kClock, 11));
  ASSERT_FALSE(f.follows(2, kClock, 12));
  EXPECT_TRUE(f.answer_refused(kClock, 12)) << "step 11 was missed";
  ASSERT_TRUE(f.follows(1, kClock, 13));
  ASSERT_FALSE(f.follows(2, kClock, 13));
  EXPECT_FALSE(f.answer_refused(kClock, 13)) << "back, the followed source answers alone";
}

}  // namespace
}  // namespace omni::msg
