#include "omni/launch/line_prefixer.hpp"

#include <gtest/gtest.h>

namespace omni::launch {
namespace {

TEST(LinePrefixer, PrefixesWholeLinesAndHoldsAPartialOne) {
  LinePrefixer p("estimator");
  EXPECT_EQ(p.feed("one\ntw"), "[estimator] one\n");
  EXPECT_EQ(p.feed("o\n\nthree"), "[estimator] two\n[estimator] \n");
  EXPECT_EQ(p.flush(), "[estimator] three\n");
  EXPECT_EQ(p.flush(), "");
}

TEST(LinePrefixer, CutsALineThatNeverEnds) {
  LinePrefixer p("x", 4);
  EXPECT_EQ(p.feed("abcdefghij"), "[x] abcd\n[x] efgh\n");
  EXPECT_EQ(p.flush(), "[x] ij\n");
}

}  // namespace
}  // namespace omni::launch
