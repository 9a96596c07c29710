// runtime::SourceLog: a service says which writer of a shared stream it follows, and names a
// second.
#include "omni/runtime/source_log.hpp"

#include <gtest/gtest.h>

namespace omni::runtime {
namespace {

bool has(const std::string& line, const char* text) {
  return line.find(text) != std::string::npos;
}

TEST(SourceLog, SaysTheFirstSourceATakeoverAndEachNewSecondWriterOnce) {
  SourceLog log("controller", "wrench_setpoint");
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

}  // namespace
}  // namespace omni::runtime
