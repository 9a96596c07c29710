#include "omni/ctl/command_delivery.hpp"

#include <gtest/gtest.h>

#include "acks.hpp"

namespace omni::ctl {
namespace {

using namespace std::chrono_literals;
using Clock = CommandDelivery::Clock;

const Clock::time_point t0{std::chrono::seconds(100)};

using test::ack;

msg::Command other(std::uint64_t id, std::uint8_t kind) {
  msg::Command c{};
  c.command_id = id;
  c.kind = kind;
  c.sender.assign("omnictl");
  c.hdr.stamp_ns = 5;
  return c;
}

CommandRequest request(const char* verb, std::uint64_t id = 7) {
  CommandRequest r = make_request(verb, {}, id);
  r.command.hdr.stamp_ns = 1'000;
  return r;
}

// The times at which a delivery left alone says its command again, up to `until`.
int resends(CommandDelivery& d, Clock::time_point from, Clock::time_point until) {
  int n = 0;
  for (auto t = from; t < until; t += 20ms) n += d.resend_due(t) ? 1 : 0;
  return n;
}

TEST(CommandDelivery, SaysItAgainEveryHalfSecondUntilThePrimaryHearsIt) {
  CommandDelivery d(make_request("takeoff", {}, 7), t0, t0 + 5s);
  EXPECT_FALSE(d.resend_due(t0 + 499ms));
  EXPECT_TRUE(d.resend_due(t0 + 500ms));
  EXPECT_FALSE(d.resend_due(t0 + 600ms)) << "one re-send per period";
  EXPECT_TRUE(d.resend_due(t0 + 1000ms));
  d.on_ack(ack(7, "controller", msg::ACK_IN_PROGRESS));
  EXPECT_EQ(resends(d, t0 + 1s, t0 + 5s), 0)
      << "heard, even IN_PROGRESS: a repeat would reach a service still working on the first";
}

TEST(CommandDelivery, AnArmGoesAgainForAMissingHalOnlyWithinTwoSeconds) {
  CommandDelivery d(request("arm"), t0, t0 + 5s);
  d.on_ack(ack(7, "controller", msg::ACK_ACCEPTED));
  EXPECT_EQ(resends(d, t0, t0 + 5s), 3) << "at 0.5, 1.0 and 1.5 s; not after the 2 s window";
  EXPECT_FALSE(d.finished(t0 + 4s)) << "the HAL's answer is still waited for";
  EXPECT_TRUE(d.finished(t0 + 5s)) << "up to the deadline";
  EXPECT_EQ(d.exit_code(), kNoAnswer);
  EXPECT_TRUE(d.take_back_arm()) << "a HAL that said nothing may have armed";

  CommandDelivery disarm(request("disarm"), t0, t0 + 5s);
  disarm.on_ack(ack(7, "controller", msg::ACK_ACCEPTED));
  EXPECT_EQ(resends(disarm, t0, t0 + 5s), 9) << "a disarm goes again up to the deadline";
  EXPECT_FALSE(disarm.take_back_arm());
}

TEST(CommandDelivery, NothingGoesAgainAfterTheControllerRefused) {
  CommandDelivery d(request("arm"), t0, t0 + 5s);
  d.on_ack(ack(7, "controller", msg::ACK_REJECTED, "no hal_status received yet"));
  EXPECT_EQ(resends(d, t0, t0 + 5s), 0) << "a HAL hearing it then would arm alone";
  EXPECT_FALSE(d.finished(t0 + 100ms));
  EXPECT_TRUE(d.finished(t0 + 100ms + CommandDelivery::kLinger));
  EXPECT_EQ(d.exit_code(), kRefused);
  EXPECT_TRUE(d.take_back_arm());
}

TEST(CommandDelivery, FinishesAMomentAfterEveryAnswerThatDecidesAndWaitsOutInProgress) {
  CommandDelivery d(request("arm"), t0, t0 + 10s);
  d.on_ack(ack(7, "controller", msg::ACK_ACCEPTED));
  d.on_ack(ack(7, "hal-px4", msg::ACK_IN_PROGRESS, "waiting for PX4"));
  EXPECT_FALSE(d.resend_due(t0 + 500ms)) << "the HAL heard it";
  EXPECT_FALSE(d.finished(t0 + 1s));
  EXPECT_FALSE(d.finished(t0 + 5s)) << "IN_PROGRESS is waited for";
  d.on_ack(ack(7, "hal-px4", msg::ACK_ACCEPTED, "armed"));
  EXPECT_FALSE(d.finished(t0 + 6s)) << "the others get a moment more";
  EXPECT_TRUE(d.finished(t0 + 6s + CommandDelivery::kLinger));
  EXPECT_EQ(d.exit_code(), kAccepted);
  EXPECT_FALSE(d.take_back_arm());
}

TEST(CommandDelivery, AHalsRefusalLeavesNothingToTakeBack) {
  CommandDelivery d(request("arm"), t0, t0 + 5s);
  d.on_ack(ack(7, "hal-sim", msg::ACK_REJECTED, "no recent actuator_command"));
  d.on_ack(ack(7, "controller", msg::ACK_ACCEPTED));
  EXPECT_EQ(d.exit_code(), kRefused);
  EXPECT_FALSE(d.take_back_arm());
}

// Another terminal killed the vehicle while this arm was still being said again for a HAL that
// missed the first: said once more, the HAL took the old arm and armed its motors after the kill.
TEST(CommandDelivery, ANewerCommandStopsTheRepeatsOfAnOlderOne) {
  CommandDelivery d(request("arm"), t0, t0 + 5s);
  d.on_ack(ack(7, "controller", msg::ACK_ACCEPTED));
  d.on_command(request("arm").command, t0 + 100ms);
  EXPECT_FALSE(d.overtaken()) << "its own writes are not newer";
  EXPECT_TRUE(d.resend_due(t0 + 500ms));
  d.on_command(other(8, msg::CMD_KILL), t0 + 100ms);
  EXPECT_TRUE(d.overtaken());
  EXPECT_EQ(resends(d, t0 + 520ms, t0 + 5s), 0);
  EXPECT_EQ(d.exit_code(), kNoAnswer) << "no HAL answered";
  EXPECT_FALSE(d.take_back_arm()) << "the newer command stands: a disarm of ours is not sent";
  EXPECT_NE(d.report().find("a newer command came (kill from 'omnictl'): this one was not said "
                            "again after it"),
            std::string::npos)
      << d.report();

  CommandDelivery takeoff(make_request("takeoff", {}, 7), t0, t0 + 5s);
  takeoff.on_command(other(8, msg::CMD_LAND), t0 + 100ms);
  EXPECT_EQ(resends(takeoff, t0, t0 + 5s), 0) << "a land is not followed by an older takeoff";
}

// What neither arms, disarms nor flies is no newer request of the same kind: omni-fly's run-until
// every 100 ms, a parameter or an allocator from another terminal. Nor is another terminal's
// command heard before this one was first written, however often it is said again after.
TEST(CommandDelivery, OnlyANewerFlightCommandStopsTheRepeats) {
  CommandDelivery d(request("arm"), t0, t0 + 5s);
  d.on_ack(ack(7, "controller", msg::ACK_ACCEPTED));
  d.older(8);
  d.on_command(other(8, msg::CMD_DISARM), t0 + 100ms);
  for (std::uint8_t kind : {msg::CMD_SIM_RUN_UNTIL, msg::CMD_SET_PARAM, msg::CMD_SET_ALLOCATOR,
                            msg::CMD_ACTUATOR_TEST}) {
    d.on_command(other(9, kind), t0 + 100ms);
  }
  EXPECT_FALSE(d.overtaken());
  EXPECT_EQ(resends(d, t0, t0 + 5s), 3);
  EXPECT_TRUE(d.take_back_arm());
  d.on_command(other(10, msg::CMD_DISARM), t0 + 100ms);
  EXPECT_TRUE(d.overtaken());
}

// Another omnictl counts its writes in hdr.seq: heard first as its third write 600 ms after this
// one's first, it was first written at least a second before, so before this one: older.
TEST(CommandDelivery, AnotherTerminalsCommandFirstHeardAsARepeatIsOlderByItsCount) {
  CommandDelivery d(request("disarm"), t0, t0 + 5s);
  msg::Command arm = other(8, msg::CMD_ARM);
  arm.hdr.seq = 3;
  d.on_command(arm, t0 + 600ms);
  EXPECT_FALSE(d.overtaken()) << "an arm first written before this disarm";
  arm.hdr.seq = 4;
  d.on_command(arm, t0 + 1100ms);
  EXPECT_FALSE(d.overtaken()) << "and said again since";
  msg::Command absurd = other(10, msg::CMD_ARM);
  absurd.hdr.seq = ~0ULL;
  d.on_command(absurd, t0 + 600ms);
  EXPECT_FALSE(d.overtaken()) << "a count past any re-send's is older, and overflows nothing";
  msg::Command later = other(9, msg::CMD_ARM);
  later.hdr.seq = 2;
  d.on_command(later, t0 + 600ms);
  EXPECT_TRUE(d.overtaken()) << "first written no earlier than 100 ms after this one";
}

TEST(CommandDelivery, AKillIsSaidAgainWhateverCameAfterIt) {
  CommandDelivery d(request("kill"), t0, t0 + 5s);
  d.on_ack(ack(7, "controller", msg::ACK_ACCEPTED));
  d.on_command(other(8, msg::CMD_ARM), t0 + 100ms);
  EXPECT_TRUE(d.overtaken());
  EXPECT_GT(resends(d, t0, t0 + 5s), 0) << "a kill still has to reach a HAL that missed it";
  EXPECT_NE(d.report().find("the kill was still said again"), std::string::npos) << d.report();
}

TEST(CommandDelivery, NothingGoesAfterTheDeadline) {
  CommandDelivery d(make_request("land", {}, 7), t0, t0 + 1s);
  EXPECT_TRUE(d.resend_due(t0 + 500ms));
  EXPECT_FALSE(d.resend_due(t0 + 1s));
  EXPECT_TRUE(d.finished(t0 + 1s));
  EXPECT_EQ(d.exit_code(), kNoAnswer);
  EXPECT_NE(d.report().find("no answer from controller (timed out)"), std::string::npos);
}

TEST(CommandIds, KeepsEachIdOnceUpToItsBound) {
  CommandIds ids;
  ids.add(5);
  ids.add(5);
  EXPECT_EQ(ids.ids().size(), 1u);
  for (std::uint64_t id = 100; id < 100 + 2 * CommandIds::kMax; ++id) ids.add(id);
  EXPECT_EQ(ids.ids().size(), CommandIds::kMax);
  EXPECT_TRUE(ids.contains(5));
  EXPECT_TRUE(ids.contains(100));
  EXPECT_FALSE(ids.contains(100 + 2 * CommandIds::kMax - 1)) << "past the bound";
}

TEST(CommandVerbs, EveryVerbHasItsName) {
  for (const char* verb : {"arm", "disarm", "kill", "takeoff", "land", "hold"}) {
    EXPECT_STREQ(verb_name(make_request(verb, {}, 1).command.kind), verb);
  }
  EXPECT_STREQ(verb_name(make_request("allocator", {"qp"}, 1).command.kind), "allocator");
  EXPECT_STREQ(verb_name(msg::CMD_ACTUATOR_TEST), "actuator-test");
  EXPECT_STREQ(verb_name(msg::CMD_SIM_RUN_UNTIL), "command");
  EXPECT_STREQ(verb_name(200), "command");
}

}  // namespace
}  // namespace omni::ctl
