#include "omni/runtime/stall_report.hpp"

#include <gtest/gtest.h>

namespace omni::runtime {
namespace {

TEST(StallReport, SaysNothingUntilAStallThenItsTotalInTheDetail) {
  StallReport r("hal-x", "the graph");
  r.update(0, 0);
  EXPECT_EQ(r.detail(), "");
  EXPECT_EQ(r.warnings(), 0u);
  r.update(1, 49'000'000);
  EXPECT_EQ(r.detail(), " stalled 49 ms");
  EXPECT_EQ(r.warnings(), 1u);
}

TEST(StallReport, WarnsOncePerNewStallNotPerUpdate) {
  StallReport r("hal-x", "the graph");
  r.update(1, 20'000'000);
  r.update(1, 20'000'000);
  r.update(1, 20'000'000);
  EXPECT_EQ(r.warnings(), 1u);
  r.update(3, 75'400'000);
  EXPECT_EQ(r.warnings(), 2u) << "two stalls since the last update are one warning";
  EXPECT_EQ(r.detail(), " stalled 75 ms");
}

}  // namespace
}  // namespace omni::runtime
