#include "omni/ctl/command_verbs.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "acks.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::ctl {
namespace {

using test::ack;

TEST(CommandVerbs, EachVerbBuildsItsCommand) {
  auto r = make_request("arm", {}, 7);
  EXPECT_EQ(r.command.kind, msg::CMD_ARM);
  EXPECT_TRUE(r.command.target.empty()) << "broadcast: the HAL arms too";
  EXPECT_EQ(r.primary, "controller");
  EXPECT_EQ(r.command.command_id, 7u);
  EXPECT_TRUE(make_request("kill", {}, 1).command.target.empty());
  EXPECT_TRUE(make_request("disarm", {}, 1).command.target.empty());

  r = make_request("takeoff", {"2.5"}, 1);
  EXPECT_EQ(r.command.kind, msg::CMD_TAKEOFF);
  EXPECT_EQ(r.command.target.view(), "controller");
  EXPECT_DOUBLE_EQ(r.command.param[0], 2.5);
  EXPECT_DOUBLE_EQ(make_request("takeoff", {}, 1).command.param[0], 0.0) << "controller default";

  r = make_request("mission", {"square.yaml"}, 1);
  EXPECT_EQ(r.command.kind, msg::CMD_MISSION);
  EXPECT_TRUE(std::filesystem::path(std::string(r.command.text.view())).is_absolute());

  EXPECT_DOUBLE_EQ(make_request("mode", {"conventional"}, 1).command.param[0],
                   msg::CONTROL_MODE_CONVENTIONAL);
  EXPECT_DOUBLE_EQ(make_request("mode", {"omni"}, 1).command.param[0], msg::CONTROL_MODE_OMNI);

  r = make_request("allocator", {"qp"}, 1);
  EXPECT_EQ(r.command.kind, msg::CMD_SET_ALLOCATOR);
  EXPECT_EQ(r.command.target.view(), "allocator");
  EXPECT_EQ(r.primary, "allocator");
  EXPECT_EQ(r.command.text.view(), "qp");

  r = make_request("param", {"velocity.xy_p", "1.5"}, 1);
  EXPECT_EQ(r.command.kind, msg::CMD_SET_PARAM);
  EXPECT_EQ(r.command.text.view(), "velocity.xy_p");
  EXPECT_DOUBLE_EQ(r.command.param[0], 1.5);
  EXPECT_EQ(make_request("land", {}, 1).command.kind, msg::CMD_LAND);
  EXPECT_EQ(make_request("hold", {}, 1).command.kind, msg::CMD_HOLD);
}

TEST(CommandVerbs, BadArgumentsAreRefusedBeforeSending) {
  EXPECT_THROW(make_request("takeoff", {"high"}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("takeoff", {"nan"}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("takeoff", {"-1"}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("mode", {"sideways"}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("mission", {}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("param", {"x"}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("param", {"x", "inf"}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("arm", {"now"}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("fly", {}, 1), std::invalid_argument);
  EXPECT_THROW(make_request("mission", {std::string(200, 'a')}, 1), std::invalid_argument);
}

TEST(AckCollector, PrimaryAcceptedAndNobodyRefusedIsSuccess) {
  AckCollector c(5, "controller");
  EXPECT_FALSE(c.on_ack(ack(6, "controller", msg::ACK_REJECTED))) << "another command's";
  EXPECT_EQ(c.exit_code(), kNoAnswer);
  EXPECT_TRUE(c.on_ack(ack(5, "hal-sim", msg::ACK_ACCEPTED)));
  EXPECT_EQ(c.exit_code(), kNoAnswer) << "the HAL alone does not decide";
  EXPECT_TRUE(c.on_ack(ack(5, "controller", msg::ACK_ACCEPTED, "armed")));
  EXPECT_EQ(c.exit_code(), kAccepted);
  EXPECT_NE(c.report().find("controller: ACCEPTED (armed)"), std::string::npos) << c.report();
  EXPECT_NE(c.report().find("hal-sim: ACCEPTED"), std::string::npos);
}

TEST(AckCollector, ARefusalAnywhereFails) {
  AckCollector c(5, "controller");
  c.on_ack(ack(5, "controller", msg::ACK_ACCEPTED));
  c.on_ack(ack(5, "hal-sim", msg::ACK_REJECTED, "not ready"));
  EXPECT_EQ(c.exit_code(), kRefused);
  AckCollector d(5, "controller");
  d.on_ack(ack(5, "controller", msg::ACK_REJECTED, "estimate not ok (lost)"));
  EXPECT_EQ(d.exit_code(), kRefused);
  EXPECT_NE(d.report().find("REJECTED (estimate not ok (lost))"), std::string::npos);
}

TEST(AckCollector, TheFirstAnswerOfEachResponderStands) {
  AckCollector c(5, "controller");
  c.on_ack(ack(5, "controller", msg::ACK_ACCEPTED));
  c.on_ack(ack(5, "controller", msg::ACK_REJECTED, "already flying"));  // a re-send's answer
  EXPECT_EQ(c.exit_code(), kAccepted);
  EXPECT_EQ(c.report().find("already flying"), std::string::npos);
}

// hal-px4 answers an arm IN_PROGRESS while PX4 works on it; the controller has long accepted. Only
// the HAL's final word decides: exiting 0 on the IN_PROGRESS would report success for an arm PX4
// may still refuse.
TEST(AckCollector, AnAnswerStillInProgressIsNoSuccess) {
  AckCollector c(5, "controller");
  c.on_ack(ack(5, "hal-px4", msg::ACK_IN_PROGRESS, "waiting for PX4"));
  EXPECT_FALSE(c.primary_heard());
  c.on_ack(ack(5, "controller", msg::ACK_ACCEPTED));
  EXPECT_TRUE(c.primary_heard());
  EXPECT_TRUE(c.any_in_progress());
  EXPECT_EQ(c.exit_code(), kNoAnswer);
  EXPECT_NE(c.report().find("no final answer from hal-px4 (still IN_PROGRESS"), std::string::npos)
      << c.report();
  AckCollector refused = c;
  c.on_ack(ack(5, "hal-px4", msg::ACK_ACCEPTED, "armed"));
  EXPECT_FALSE(c.any_in_progress());
  EXPECT_EQ(c.exit_code(), kAccepted);
  refused.on_ack(ack(5, "hal-px4", msg::ACK_REJECTED, "PX4 refused the arm"));
  EXPECT_EQ(refused.exit_code(), kRefused);
}

// A primary that has said IN_PROGRESS has heard the command: it is not sent again.
TEST(AckCollector, APrimaryInProgressHasHeardTheCommand) {
  AckCollector c(5, "hal-px4");
  c.on_ack(ack(5, "hal-px4", msg::ACK_IN_PROGRESS));
  EXPECT_TRUE(c.primary_heard());
  EXPECT_FALSE(c.primary_answered());
}

// arm, disarm and kill: the HAL arms and stops the motors, so its silence is no success. A HAL
// whose reader matched after the first send missed an arm the controller accepted, and omnictl
// said 0 for a vehicle whose motors never armed.
TEST(AckCollector, ForArmDisarmAndKillAHalMustAnswerToo) {
  for (const char* verb : {"arm", "disarm", "kill"}) {
    EXPECT_TRUE(make_request(verb, {}, 1).hal_answers) << verb;
  }
  EXPECT_FALSE(make_request("takeoff", {}, 1).hal_answers);
  EXPECT_FALSE(make_request("allocator", {"constrained"}, 1).hal_answers);

  AckCollector c(5, "controller", /*hal_answers=*/true);
  EXPECT_TRUE(c.hal_unheard());
  c.on_ack(ack(5, "allocator", msg::ACK_ACCEPTED));
  EXPECT_TRUE(c.hal_unheard()) << "only a hal-* responder is a HAL";
  c.on_ack(ack(5, "controller", msg::ACK_ACCEPTED));
  EXPECT_TRUE(c.hal_unheard()) << "sent again until a HAL hears it";
  EXPECT_FALSE(c.settled());
  EXPECT_EQ(c.exit_code(), kNoAnswer);
  EXPECT_NE(c.report().find("no answer from a HAL (hal-sim, hal-px4) (timed out)"),
            std::string::npos)
      << c.report();
  c.on_ack(ack(5, "hal-px4", msg::ACK_IN_PROGRESS, "waiting for PX4"));
  EXPECT_FALSE(c.hal_unheard());
  EXPECT_FALSE(c.settled());
  EXPECT_EQ(c.exit_code(), kNoAnswer);
  c.on_ack(ack(5, "hal-px4", msg::ACK_ACCEPTED, "armed"));
  EXPECT_TRUE(c.settled());
  EXPECT_FALSE(c.hal_refused());
  EXPECT_EQ(c.exit_code(), kAccepted);
  EXPECT_EQ(c.report().find("no answer from a HAL"), std::string::npos) << c.report();

  AckCollector hal_refused(6, "controller", true);
  hal_refused.on_ack(ack(6, "hal-sim", msg::ACK_REJECTED, "no recent actuator_command"));
  hal_refused.on_ack(ack(6, "controller", msg::ACK_ACCEPTED));
  EXPECT_TRUE(hal_refused.settled());
  EXPECT_TRUE(hal_refused.hal_refused()) << "nothing armed: nothing to take back";
  EXPECT_EQ(hal_refused.exit_code(), kRefused);

  AckCollector allocator(7, "allocator");
  allocator.on_ack(ack(7, "allocator", msg::ACK_ACCEPTED));
  EXPECT_FALSE(allocator.hal_unheard()) << "no HAL is asked for what it does not answer";
  EXPECT_TRUE(allocator.settled());
  EXPECT_EQ(allocator.exit_code(), kAccepted);
}

// An arm the controller refused is not sent again for a HAL that missed it: heard then, the HAL
// would arm its motors alone. Nothing more decides, so the answer is final at once.
TEST(AckCollector, AfterTheControllersRefusalNoHalIsWaitedFor) {
  AckCollector c(5, "controller", /*hal_answers=*/true);
  c.on_ack(ack(5, "controller", msg::ACK_REJECTED, "no hal_status received yet"));
  EXPECT_FALSE(c.hal_unheard());
  EXPECT_TRUE(c.settled());
  EXPECT_EQ(c.exit_code(), kRefused);
  EXPECT_FALSE(c.hal_refused()) << "a HAL that said nothing may have armed: taken back";
  AckCollector split(6, "controller", true);
  split.on_ack(ack(6, "hal-sim", msg::ACK_ACCEPTED, "armed"));
  split.on_ack(ack(6, "controller", msg::ACK_REJECTED, "estimate not ok (uninitialised)"));
  EXPECT_EQ(split.exit_code(), kRefused);
  EXPECT_FALSE(split.hal_refused()) << "the HAL armed alone: omnictl takes it back";
}

TEST(AckCollector, SilenceIsReportedAsATimeout) {
  AckCollector c(5, "allocator");
  EXPECT_EQ(c.exit_code(), kNoAnswer);
  EXPECT_NE(c.report().find("no answer from allocator (timed out)"), std::string::npos);
}

}  // namespace
}  // namespace omni::ctl
