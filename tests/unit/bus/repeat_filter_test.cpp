// What a stage or a recorder takes as a sample said again, and nothing else.
#include "omni/msg/repeat_filter.hpp"

#include <gtest/gtest.h>

namespace omni::msg {
namespace {

TEST(RepeatFilter, OnlyTheSampleJustHeardSaidAgainIsARepeat) {
  RepeatFilter f;
  const msg::StampHeader a{1000, 1000, 1, 7};
  EXPECT_FALSE(f.repeat(a));
  EXPECT_TRUE(f.repeat(a));
  EXPECT_TRUE(f.repeat(a));
  // The next step, and anything that differs in one field, is new.
  EXPECT_FALSE(f.repeat({2000, 2000, 2, 7}));
  EXPECT_FALSE(f.repeat({2000, 2000, 3, 7}));
  EXPECT_FALSE(f.repeat({2000, 2000, 3, 8}));
  EXPECT_FALSE(f.repeat({2000, 1999, 3, 8}));
  EXPECT_FALSE(f.repeat({2001, 1999, 3, 8}));
  // An older sample that is not the last one is not a repeat.
  EXPECT_FALSE(f.repeat(a));
  EXPECT_EQ(f.repeats(), 2u);
}

}  // namespace
}  // namespace omni::msg
