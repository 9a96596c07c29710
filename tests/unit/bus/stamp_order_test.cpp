// A stage's rule for the stamps of one input stream: forward, and no further ahead in one
// sample than a stream moves unless the samples after it agree.
#include "omni/msg/stamp_order.hpp"

#include <gtest/gtest.h>

namespace omni::msg {
namespace {

using Verdict = StampOrder::Verdict;
constexpr std::uint64_t kMs = 1'000'000;

TEST(StampOrder, TakesAStreamThatMovesForward) {
  StampOrder strict(/*equal_allowed=*/false);
  EXPECT_EQ(strict.judge(5 * kMs), Verdict::kInOrder) << "the first stamp comes first";
  strict.take(5 * kMs);
  EXPECT_EQ(strict.judge(5 * kMs), Verdict::kNotAfter);
  EXPECT_EQ(strict.judge(4 * kMs), Verdict::kNotAfter);
  EXPECT_EQ(strict.judge(6 * kMs), Verdict::kInOrder);
  EXPECT_EQ(strict.judge(5 * kMs + StampOrder::kDefaultMaxLeadNs), Verdict::kInOrder)
      << "a gap of the whole lead is still in order";

  StampOrder same_ok(/*equal_allowed=*/true);
  same_ok.take(5 * kMs);
  EXPECT_EQ(same_ok.judge(5 * kMs), Verdict::kInOrder);
  EXPECT_EQ(same_ok.judge(4 * kMs), Verdict::kNotAfter);
}

TEST(StampOrder, OneStampFromTheFarFutureIsRefusedAndTheStreamGoesOn) {
  StampOrder order(/*equal_allowed=*/false);
  order.take(10 * kMs);
  EXPECT_EQ(order.judge(1'000'000'000'000'000'000ULL), Verdict::kJumpedAhead);
  // Not taken: the samples after it are judged against the last good one.
  EXPECT_EQ(order.judge(11 * kMs), Verdict::kInOrder);
  order.take(11 * kMs);
  EXPECT_EQ(order.last_ns(), 11 * kMs);
  // Two bad stamps in a row, not one after the other within the lead, do not confirm each other.
  EXPECT_EQ(order.judge(900'000'000'000'000'000ULL), Verdict::kJumpedAhead);
  EXPECT_EQ(order.judge(800'000'000'000'000'000ULL), Verdict::kJumpedAhead);
  EXPECT_EQ(order.judge(12 * kMs), Verdict::kInOrder);
}

TEST(StampOrder, AStreamThatResumedAfterAGapIsTakenOnceItsSamplesAgree) {
  StampOrder order(/*equal_allowed=*/false);
  order.take(10 * kMs);
  const std::uint64_t resumed = 10 * kMs + 5 * StampOrder::kDefaultMaxLeadNs;
  for (int i = 0; i + 1 < StampOrder::kConfirmations; ++i) {
    EXPECT_EQ(order.judge(resumed + static_cast<std::uint64_t>(i) * kMs), Verdict::kJumpedAhead);
  }
  const std::uint64_t confirming =
      resumed + static_cast<std::uint64_t>(StampOrder::kConfirmations - 1) * kMs;
  EXPECT_EQ(order.judge(confirming), Verdict::kInOrder);
  order.take(confirming);
  EXPECT_EQ(order.judge(confirming + kMs), Verdict::kInOrder);
  EXPECT_EQ(order.judge(20 * kMs), Verdict::kNotAfter) << "the old stream is behind it now";
}

TEST(StampOrder, ARestartTakesAnyStampFirst) {
  StampOrder order(/*equal_allowed=*/false);
  order.take(10 * StampOrder::kDefaultMaxLeadNs);
  order.restart();
  EXPECT_FALSE(order.started());
  EXPECT_EQ(order.judge(1), Verdict::kInOrder);
}

TEST(StampOrder, ReasonsNameTheRule) {
  EXPECT_EQ(stamp_reason(Verdict::kInOrder, "went back"), nullptr);
  EXPECT_STREQ(stamp_reason(Verdict::kNotAfter, "went back"), "went back");
  EXPECT_NE(stamp_reason(Verdict::kJumpedAhead, "went back"), nullptr);
}

}  // namespace
}  // namespace omni::msg
