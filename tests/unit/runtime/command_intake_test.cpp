#include "omni/runtime/command_intake.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace omni::runtime {
namespace {

struct CountingJudge {
  int calls = 0;
  std::uint8_t operator()(const msg::Command&, const char*& reason) {
    ++calls;
    reason = "judged";
    return msg::ACK_ACCEPTED;
  }
};

TEST(CommandIntake, ANonFiniteParameterIsRefusedCountedAndNeverJudged) {
  CommandIntake intake("hal-sim", nullptr);
  CountingJudge judge;
  msg::Command c = make_command(3, "omnictl", "", msg::CMD_DISARM);
  c.param[2] = std::numeric_limits<double>::quiet_NaN();
  const auto ack = intake.answer(c, judge);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->result, msg::ACK_REJECTED);
  EXPECT_EQ(ack->reason, std::string_view("a parameter is not finite"));
  EXPECT_EQ(ack->responder, std::string_view("hal-sim"));
  EXPECT_EQ(ack->command_id, 3u);
  EXPECT_EQ(judge.calls, 0);
  EXPECT_EQ(intake.malformed(), 1u);
  c.param[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(intake.answer(c, judge)->result, msg::ACK_REJECTED);
  EXPECT_EQ(intake.malformed(), 2u);
}

// A judge that finds a request asks for what cannot be has it counted at the door's count.
TEST(CommandIntake, ABadRequestIsCountedApartFromTheMalformed) {
  CommandIntake intake("allocator", nullptr);
  msg::Command c = make_command(5, "omnictl", "allocator", msg::CMD_SET_ALLOCATOR);
  c.text.assign("magic");
  intake.count_bad_request(c, "unknown allocator 'magic'");
  EXPECT_EQ(intake.bad_requests(), 1u);
  EXPECT_EQ(intake.malformed(), 0u);
}

TEST(CommandIntake, AWellFormedCommandIsTheJudgesAndNotCounted) {
  CommandIntake intake("hal-sim", nullptr);
  CountingJudge judge;
  const auto ack = intake.answer(make_command(4, "omnictl", "", msg::CMD_ARM), judge);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->result, msg::ACK_ACCEPTED);
  EXPECT_EQ(ack->reason, std::string_view("judged"));
  EXPECT_EQ(judge.calls, 1);
  EXPECT_EQ(intake.malformed(), 0u);
}

// Another service's command is that service's to judge, malformed or not.
TEST(CommandIntake, AMalformedCommandForAnotherServiceIsNotCountedHere) {
  CommandIntake intake("hal-sim", nullptr);
  CountingJudge judge;
  msg::Command c = make_command(5, "omnictl", "allocator", msg::CMD_SET_ALLOCATOR);
  c.param[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(intake.answer(c, judge).has_value());
  EXPECT_EQ(intake.malformed(), 0u);
}

// An unknown kind is counted wherever it arrives, but answered only where it was named.
TEST(CommandIntake, AnUnknownKindIsCountedAndAnsweredOnlyWhenNamed) {
  CommandIntake intake("controller", nullptr);
  CountingJudge judge;
  EXPECT_FALSE(intake.answer(make_command(6, "omnictl", "", 0), judge).has_value());
  const auto named = intake.answer(make_command(7, "omnictl", "controller", 200), judge);
  ASSERT_TRUE(named.has_value());
  EXPECT_EQ(named->result, msg::ACK_UNSUPPORTED);
  EXPECT_EQ(named->reason, std::string_view("unknown command kind"));
  EXPECT_EQ(judge.calls, 0);
  EXPECT_EQ(intake.malformed(), 2u);
}

TEST(CommandIntake, RefusesTellsAServiceThatAnswersOnItsOwnWhatToSend) {
  CommandIntake intake("hal-px4", nullptr);
  std::optional<msg::CommandAck> ack;
  msg::Command c = make_command(8, "omnictl", "hal-px4", msg::CMD_ACTUATOR_TEST);
  EXPECT_FALSE(intake.refuses(c, ack));
  EXPECT_FALSE(ack.has_value());
  c.param[1] = -std::numeric_limits<double>::infinity();
  EXPECT_TRUE(intake.refuses(c, ack));
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->result, msg::ACK_REJECTED);
  EXPECT_EQ(ack->kind, msg::CMD_ACTUATOR_TEST);

  // Handed to a sender instead: the same ack, sent once; nothing for a good command.
  std::vector<msg::CommandAck> sent;
  const auto send = [&](const msg::CommandAck& a) { sent.push_back(a); };
  EXPECT_TRUE(intake.refuses(c, send));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].result, msg::ACK_REJECTED);
  EXPECT_EQ(sent[0].command_id, 8u);
  c.param[1] = 0.5;
  EXPECT_FALSE(intake.refuses(c, send));
  EXPECT_EQ(sent.size(), 1u);
  EXPECT_EQ(intake.malformed(), 2u);
}

}  // namespace
}  // namespace omni::runtime
