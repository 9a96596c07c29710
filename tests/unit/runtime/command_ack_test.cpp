#include "omni/runtime/command_ack.hpp"

#include <gtest/gtest.h>

namespace omni::runtime {
namespace {

std::uint8_t only_arm(const msg::Command& cmd, const char*& reason) {
  if (cmd.kind == msg::CMD_ARM) {
    reason = "refused for the test";
    return msg::ACK_REJECTED;
  }
  reason = "not mine";
  return msg::ACK_UNSUPPORTED;
}

msg::Command command(std::uint8_t kind, const char* target) {
  msg::Command c;
  c.command_id = 77;
  c.kind = kind;
  c.target.assign(target);
  return c;
}

TEST(AnswerCommand, AHandledBroadcastIsAckedWithTheJudgesResultAndReason) {
  const auto ack = answer_command(command(msg::CMD_ARM, ""), "controller", only_arm);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->command_id, 77u);
  EXPECT_EQ(ack->result, msg::ACK_REJECTED);
  EXPECT_EQ(ack->responder, std::string_view("controller"));
  EXPECT_EQ(ack->reason, std::string_view("refused for the test"));
}

TEST(AnswerCommand, AnUnhandledBroadcastGetsNoAck) {
  EXPECT_FALSE(answer_command(command(msg::CMD_LAND, ""), "controller", only_arm).has_value());
}

TEST(AnswerCommand, AnUnhandledCommandAddressedByNameIsAckedUnsupported) {
  const auto ack = answer_command(command(msg::CMD_LAND, "controller"), "controller", only_arm);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->result, msg::ACK_UNSUPPORTED);
}

TEST(AnswerCommand, ACommandForAnotherServiceIsIgnored) {
  EXPECT_FALSE(
      answer_command(command(msg::CMD_ARM, "hal-sim"), "controller", only_arm).has_value());
}

}  // namespace
}  // namespace omni::runtime
