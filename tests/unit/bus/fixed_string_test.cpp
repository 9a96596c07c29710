#include "omni/msg/fixed_string.hpp"

#include <gtest/gtest.h>

namespace omni::msg {
namespace {

TEST(FixedString, HoldsUpToItsCapacityAndReportsTruncation) {
  FixedString<4> s;
  EXPECT_TRUE(s.empty());
  EXPECT_TRUE(s.assign("abcd"));
  EXPECT_EQ(s.view(), "abcd");
  EXPECT_FALSE(s.assign("abcdef"));
  EXPECT_EQ(s.view(), "abcd");
  EXPECT_EQ(s.size(), 4u);
}

TEST(FixedString, EqualityIgnoresWhatAShorterValueLeftBehind) {
  FixedString<8> a("longtext");
  a.assign("ab");
  const FixedString<8> b("ab");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, std::string_view("ab"));
}

}  // namespace
}  // namespace omni::msg
