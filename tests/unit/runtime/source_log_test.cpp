// runtime::SourceLog: a service says which writer of a shared stream it follows, and names a
// second.
#include "omni/runtime/source_log.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace omni::runtime {
namespace {

constexpr std::chrono::nanoseconds kEveryLine{0};

bool has(const std::string& line, const char* text) {
  return line.find(text) != std::string::npos;
}

TEST(SourceLog, SaysTheFirstSourceATakeoverAndEachNewSecondWriterOnce) {
  SourceLog log("controller", "wrench_setpoint", kEveryLine);
  const std::string first = log.update(11, 0);
  EXPECT_TRUE(has(first, "following the controller of source_id 11")) << first;
  EXPECT_EQ(log.update(11, 0), "") << "nothing changed";

  const std::string second = log.update(11, 22);
  EXPECT_TRUE(has(second, "another controller (source_id 22)")) << second;
  EXPECT_TRUE(has(second, "(source_id 11)")) << second;
  EXPECT_EQ(log.update(11, 22), "") << "said once, not for each refused sample";

  const std::string takeover = log.update(22, 22);
  EXPECT_TRUE(has(takeover, "source_id 22 took over from source_id 11")) << takeover;
  EXPECT_EQ(log.update(22, 22), "") << "the refused id is now the followed one: no second writer";
  const std::string old_back = log.update(22, 11);
  EXPECT_TRUE(has(old_back, "another controller (source_id 11)")) << old_back;
}

// A third writer beside a second: their refused samples alternate, and each is named once.
TEST(SourceLog, TwoOtherWritersAlternatingAreEachNamedOnce) {
  SourceLog log("estimator", "vehicle_state", kEveryLine);
  log.update(1, 0);
  EXPECT_NE(log.update(1, 2), "");
  int lines = 0;
  for (int i = 0; i < 1000; ++i) lines += log.update(1, 2 + i % 2).empty() ? 0 : 1;
  EXPECT_EQ(lines, 1) << "3 named once, 2 not again";
}

// A takeover forgets who was named: the one followed before, refused after a later takeover, is
// named again.
TEST(SourceLog, AWriterFollowedOnceIsNamedAgainWhenRefusedLater) {
  SourceLog log("controller", "wrench_setpoint", kEveryLine);
  log.update(1, 0);
  EXPECT_NE(log.update(1, 2), "");
  log.update(2, 2);  // 2 took over from 1
  EXPECT_NE(log.update(2, 3), "");
  log.update(3, 3);  // 3 took over from 2, stalled
  const std::string back = log.update(3, 2);
  EXPECT_TRUE(has(back, "another controller (source_id 2)")) << back;
}

// The refusals' lines are rate-limited: a flood of new ids is not a flood of lines.
TEST(SourceLog, NewOtherSourcesAreNamedAtALimitedRate) {
  SourceLog log("controller", "wrench_setpoint");
  log.update(1, 0);
  int lines = 0;
  for (std::uint32_t id = 2; id < 1000; ++id) lines += log.update(1, id).empty() ? 0 : 1;
  EXPECT_EQ(lines, 1);
}

// One the limit held back (a second controller just after a restart's line) is named once it
// allows, not left unnamed.
TEST(SourceLog, AnOtherSourceHeldBackByTheRateLimitIsNamedLater) {
  SourceLog log("controller", "wrench_setpoint", std::chrono::milliseconds(200));
  log.update(1, 0);
  EXPECT_NE(log.update(1, 2), "");
  EXPECT_EQ(log.update(1, 3), "") << "held back";
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  const std::string later = log.update(1, 3);
  EXPECT_TRUE(has(later, "another controller (source_id 3)")) << later;
  EXPECT_EQ(log.update(1, 2), "") << "2 was named";
}

}  // namespace
}  // namespace omni::runtime
