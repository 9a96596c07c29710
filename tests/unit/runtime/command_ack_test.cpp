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
  return make_command(77, "test", target, kind);
}

TEST(MakeCommand, CarriesEveryFieldItIsGivenAndNothingElse) {
  const msg::Command c =
      make_command(5, "omni-fly", "allocator", msg::CMD_SET_ALLOCATOR, 1.5, "constrained");
  EXPECT_EQ(c.command_id, 5u);
  EXPECT_EQ(c.sender, std::string_view("omni-fly"));
  EXPECT_EQ(c.target, std::string_view("allocator"));
  EXPECT_EQ(c.kind, msg::CMD_SET_ALLOCATOR);
  EXPECT_EQ(c.param[0], 1.5);
  EXPECT_EQ(c.text, std::string_view("constrained"));
  EXPECT_EQ(c.hdr.stamp_ns, 0u);
  EXPECT_EQ(c.hdr.origin_ns, 0u);
  EXPECT_EQ(c.hdr.seq, 0u);
  EXPECT_EQ(c.hdr.clock_id, 0u);
  for (std::size_t i = 1; i < c.param.size(); ++i) EXPECT_EQ(c.param[i], 0.0) << i;
  const msg::Command broadcast = make_command(6, "omnictl", "", msg::CMD_ARM);
  EXPECT_TRUE(addressed_to(broadcast, "hal-sim"));
  EXPECT_TRUE(broadcast.text.empty());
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
