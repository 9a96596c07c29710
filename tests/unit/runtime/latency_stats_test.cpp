#include "omni/runtime/latency_stats.hpp"

#include <gtest/gtest.h>

namespace omni::runtime {
namespace {

TEST(LatencyStats, PercentilesOfAKnownSet) {
  LatencyStats s;
  for (std::uint64_t i = 1; i <= 1000; ++i) s.record(i * 1000);
  const auto sum = s.take();
  EXPECT_EQ(sum.count, 1000u);
  EXPECT_NEAR(sum.p50, 500'000, 1000);
  EXPECT_NEAR(sum.p99, 990'000, 1000);
  EXPECT_EQ(sum.max, 1'000'000u);
  EXPECT_EQ(s.take().count, 0u) << "take() empties the window";
}

TEST(LatencyStats, KeepsOnlyTheNewestWindowAndSaturatesHugeValues) {
  LatencyStats s;
  for (std::size_t i = 0; i < LatencyStats::kWindow; ++i) s.record(5'000'000'000ull);
  for (std::size_t i = 0; i < LatencyStats::kWindow; ++i) s.record(10);
  const auto sum = s.take();
  EXPECT_EQ(sum.count, LatencyStats::kWindow);
  EXPECT_EQ(sum.max, 10u);
  LatencyStats big;
  big.record(5'000'000'000ull);
  EXPECT_EQ(big.take().max, UINT32_MAX);
}

}  // namespace
}  // namespace omni::runtime
