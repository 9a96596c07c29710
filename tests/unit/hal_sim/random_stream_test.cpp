#include "omni/hal_sim/sensors/random_stream.hpp"

#include <array>
#include <cstdio>

#include <gtest/gtest.h>

#include "sample_stats.hpp"

namespace omni::hal_sim {
namespace {

TEST(RandomStream, NormalHasZeroMeanAndUnitVariance) {
  RandomStream stream(42, 7);
  test::SampleStats stats;
  constexpr std::size_t kDraws = 200'000;
  for (std::size_t i = 0; i < kDraws; ++i) stats.add(stream.normal());
  std::printf("normal: mean %.5f stddev %.5f over %zu draws\n", stats.mean(), stats.stddev(),
              kDraws);
  EXPECT_NEAR(stats.mean(), 0.0, test::mean_tolerance(1.0, kDraws));
  EXPECT_NEAR(stats.stddev(), 1.0, test::stddev_tolerance(1.0, kDraws));
}

TEST(RandomStream, Uniform01StaysInRangeWithTheRightMoments) {
  RandomStream stream(42, 8);
  test::SampleStats stats;
  constexpr std::size_t kDraws = 200'000;
  for (std::size_t i = 0; i < kDraws; ++i) {
    const double u = stream.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    stats.add(u);
  }
  const double sigma = std::sqrt(1.0 / 12.0);
  EXPECT_NEAR(stats.mean(), 0.5, test::mean_tolerance(sigma, kDraws));
  EXPECT_NEAR(stats.variance(), 1.0 / 12.0, 0.01 * (1.0 / 12.0));
}

TEST(RandomStream, UniformIntCoversItsRangeEvenly) {
  RandomStream stream(3, 1);
  std::array<std::size_t, 5> counts{};
  constexpr std::size_t kDraws = 100'000;
  for (std::size_t i = 0; i < kDraws; ++i) {
    const std::uint32_t v = stream.uniform_int(3, 7);
    ASSERT_GE(v, 3u);
    ASSERT_LE(v, 7u);
    ++counts[v - 3];
  }
  for (std::size_t count : counts) {
    EXPECT_NEAR(static_cast<double>(count) / kDraws, 0.2, test::fraction_tolerance(0.2, kDraws));
  }
  EXPECT_EQ(stream.uniform_int(9, 9), 9u);
}

TEST(RandomStream, SameSeedAndIdReplayOthersDiffer) {
  RandomStream a(11, 2);
  RandomStream b(11, 2);
  RandomStream other_id(11, 3);
  RandomStream other_seed(12, 2);
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal();
    ASSERT_EQ(x, b.normal());
    ASSERT_NE(x, other_id.normal());
    ASSERT_NE(x, other_seed.normal());
  }
  EXPECT_NE(derive_stream_seed(1, 0), derive_stream_seed(2, 0));
  EXPECT_NE(derive_stream_seed(1, 0), derive_stream_seed(1, 1));
}

}  // namespace
}  // namespace omni::hal_sim
