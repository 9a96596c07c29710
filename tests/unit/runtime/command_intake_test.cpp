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
  c.command_id = 4;  // a new request; the same id again would be a repeat of the first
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

// A sender says a command again until it hears an answer. The repeat is the same request: it gets
// the answer the first one had, and the judge does not act a second time.
TEST(CommandIntake, ARepeatGetsTheAnswerItHadAndIsNotJudgedAgain) {
  CommandIntake intake("allocator", nullptr);
  CountingJudge judge;
  msg::Command swap = make_command(20, "omnictl", "allocator", msg::CMD_SET_ALLOCATOR);
  swap.hdr.stamp_ns = 5'000;
  const auto first = intake.answer(swap, judge);
  ASSERT_TRUE(first.has_value());
  const auto again = intake.answer(swap, judge);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(*again, *first);
  EXPECT_EQ(judge.calls, 1);
  // A new request is judged, whichever of id, kind or stamp tells it apart.
  msg::Command other = swap;
  other.command_id = 21;
  intake.answer(other, judge);
  other = swap;
  other.hdr.stamp_ns = 6'000;
  intake.answer(other, judge);
  other = swap;
  other.kind = msg::CMD_ARM;
  intake.answer(other, judge);
  EXPECT_EQ(judge.calls, 4);
  // An unstamped command is new every time (a bench retrying under one id).
  const msg::Command unstamped = make_command(23, "bench", "allocator", msg::CMD_SET_ALLOCATOR);
  intake.answer(unstamped, judge);
  intake.answer(unstamped, judge);
  EXPECT_EQ(judge.calls, 6);
  // A malformed command said again is answered again, and counted once.
  msg::Command bad = make_command(22, "omnictl", "allocator", msg::CMD_SET_ALLOCATOR);
  bad.hdr.stamp_ns = 8'000;
  bad.param[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(intake.answer(bad, judge)->result, msg::ACK_REJECTED);
  EXPECT_EQ(intake.answer(bad, judge)->result, msg::ACK_REJECTED);
  EXPECT_EQ(intake.malformed(), 1u);
}

// A service that answers IN_PROGRESS and later finally (hal-px4, waiting for PX4) answers a repeat
// with its newest answer: IN_PROGRESS while it waits, the final one after.
TEST(CommandIntake, ARepeatGetsTheNewestAnswerTheServiceGave) {
  CommandIntake intake("hal-px4", nullptr);
  msg::Command arm = make_command(30, "omnictl", "", msg::CMD_ARM);
  arm.hdr.stamp_ns = 7'000;
  std::vector<msg::CommandAck> sent;
  const auto send = [&](const msg::CommandAck& a) { sent.push_back(a); };
  EXPECT_FALSE(intake.repeats(arm, send));
  intake.remember(make_ack(arm, "hal-px4", msg::ACK_IN_PROGRESS, "sent to PX4"));
  EXPECT_TRUE(intake.repeats(arm, send));
  intake.remember(make_ack(arm, "hal-px4", msg::ACK_ACCEPTED, ""));
  EXPECT_TRUE(intake.repeats(arm, send));
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].result, msg::ACK_IN_PROGRESS);
  EXPECT_EQ(sent[1].result, msg::ACK_ACCEPTED);
}

// The memory is bounded: the oldest answers make room, and a repeat of one forgotten is judged.
TEST(CommandIntake, OnlyTheLatestAnswersAreRemembered) {
  CommandIntake intake("controller", nullptr);
  CountingJudge judge;
  const auto land = [](std::uint64_t id) {
    msg::Command c = make_command(id, "omnictl", "", msg::CMD_LAND);
    c.hdr.stamp_ns = 1'000 * id;
    return c;
  };
  for (std::uint64_t id = 1; id <= 17; ++id) intake.answer(land(id), judge);
  ASSERT_EQ(judge.calls, 17);
  intake.answer(land(17), judge);
  intake.answer(land(2), judge);
  EXPECT_EQ(judge.calls, 17);
  intake.answer(land(1), judge);
  EXPECT_EQ(judge.calls, 18);
}

}  // namespace
}  // namespace omni::runtime
