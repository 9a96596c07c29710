#include "omni/hal_sim/imu_publications.hpp"

#include <gtest/gtest.h>

namespace omni::hal_sim {
namespace {

constexpr std::uint64_t kStepNs = 1'000'000;

TEST(ImuPublications, GivesThePublicationTimeOfARecentImuByItsStamp) {
  ImuPublications p;
  for (std::uint64_t k = 0; k < 10; ++k) p.record(k * kStepNs, 5'000'000 + k * kStepNs + 300);
  ASSERT_TRUE(p.published_at(9 * kStepNs).has_value());
  EXPECT_EQ(*p.published_at(9 * kStepNs), 5'000'000 + 9 * kStepNs + 300);
  EXPECT_EQ(*p.published_at(0), 5'000'300u);
}

TEST(ImuPublications, KnowsNothingOfAStampItNeverSentOrHasForgotten) {
  ImuPublications p;
  EXPECT_FALSE(p.published_at(0).has_value()) << "nothing recorded yet";
  const std::uint64_t count = ImuPublications::kCapacity + 5;
  for (std::uint64_t k = 0; k < count; ++k) p.record(k * kStepNs, k * kStepNs + 1);
  EXPECT_FALSE(p.published_at(4 * kStepNs).has_value()) << "older than the last kCapacity";
  EXPECT_TRUE(p.published_at(5 * kStepNs).has_value()) << "the oldest one kept";
  EXPECT_FALSE(p.published_at(count * kStepNs).has_value()) << "not sent yet";
  EXPECT_FALSE(p.published_at(kStepNs / 2).has_value()) << "no imu had this stamp";
}

}  // namespace
}  // namespace omni::hal_sim
