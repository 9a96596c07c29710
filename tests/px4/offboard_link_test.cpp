// The offboard handshake and its safety rules over made-up data time.
#include <gtest/gtest.h>

#include "omni/hal_px4/offboard_link.hpp"
#include "omni/msg/health.hpp"

namespace omni::hal_px4 {
namespace {

namespace Cmd = px4_msgs::msg::VehicleCommand_Constants;
namespace AckC = px4_msgs::msg::VehicleCommandAck_Constants;
namespace Status = px4_msgs::msg::VehicleStatus_Constants;
constexpr std::uint64_t kMs = 1'000'000;

px4_msgs::msg::dds_::VehicleStatus_ status(bool armed, std::uint8_t nav, std::uint64_t px4_us = 1) {
  px4_msgs::msg::dds_::VehicleStatus_ s{};
  s.timestamp = px4_us;
  s.arming_state = armed ? Status::ARMING_STATE_ARMED : Status::ARMING_STATE_DISARMED;
  s.nav_state = nav;
  return s;
}

px4_msgs::msg::dds_::VehicleCommandAck_ ack(std::uint32_t command, std::uint8_t result) {
  px4_msgs::msg::dds_::VehicleCommandAck_ a{};
  a.command = command;
  a.result = result;
  // PX4 addresses its ack to the command's source: ours, by LinkConfig's defaults.
  a.target_system = LinkConfig{}.source_system;
  a.target_component = LinkConfig{}.source_component;
  return a;
}

msg::Command graph_command(std::uint8_t kind, std::uint64_t id = 7) {
  msg::Command c{};
  c.kind = kind;
  c.command_id = id;
  c.target.assign("hal-px4");
  return c;
}

// A link with the heartbeat running from t = 0 and PX4 connected, disarmed.
struct Fixture {
  OffboardLink link;
  std::uint64_t t = 0;
  OffboardLink::Outbox out;

  explicit Fixture(LinkConfig config = {}, bool imu_told = true) : link(config) {
    link.plausible();
    if (imu_told) link.set_sensors_fresh(true);
    advance(0);
    link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), t, out);
  }
  void advance(std::uint64_t dt_ns) {
    const std::uint64_t end = t + dt_ns;
    do {
      if (link.heartbeat_due(t)) link.heartbeat_sent(t);
      link.on_tick(t, out);
      t += kMs;
    } while (t <= end);
    t = end;
  }
  // Past the heartbeat's warm-up, with PX4 disarmed in position mode: an arm may start.
  void ready() {
    advance(600 * kMs);
    link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), t, out);
    advance(600 * kMs);
    link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), t, out);
  }
  // Time passes with PX4 armed in `nav` (position mode: a pilot flying it), its status every
  // 10 ms, and unless the graph is dead its commands still coming as they were (a re-entry needs
  // them fresh and armed at the warm-up's end).
  void fly_by_pilot(std::uint64_t dt_ns, std::uint8_t nav = Status::NAVIGATION_STATE_POSCTL,
                    bool graph_alive = true) {
    for (const std::uint64_t end = t + dt_ns; t < end;) {
      advance(10 * kMs);
      if (graph_alive) link.on_actuator_command(t);
      link.on_vehicle_status(status(true, nav), t, out);
    }
  }
  // Flown by the graph, taken over by the pilot, and a re-entry asked for (warming up).
  void taken_over_and_reentering() {
    ready();
    arm();
    link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), t, out);
    ASSERT_EQ(link.phase(), OffboardLink::Phase::kTakenOver);
    graph_flying();
    std::string reason;
    ASSERT_EQ(command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
    out.commands.clear();
    out.acks.clear();
  }
  // On the ground, an arm whose DO_SET_MODE PX4 accepted: the arm itself awaits PX4's answer.
  void ground_arm_awaited() {
    ready();
    graph_flying();
    std::string reason;
    ASSERT_EQ(command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
    link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), t, out);
  }
  // One tick of the caller's timer at `at`, however late it comes.
  void tick_at(std::uint64_t at) {
    t = at;
    if (link.heartbeat_due(t)) link.heartbeat_sent(t);
    link.on_tick(t, out);
  }
  std::uint8_t command(std::uint8_t kind, std::string& reason) {
    return link.on_command(graph_command(kind), t, reason, out);
  }
  // Runs the whole arm sequence with PX4 accepting.
  void arm() {
    std::string reason;
    ASSERT_EQ(command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
    link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), t, out);
    link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_OFFBOARD), t, out);
    link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED), t,
                out);
    link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), t, out);
    ASSERT_TRUE(link.flying_allowed());
    graph_flying();
  }
  // The graph's commands come, armed, as a flying graph's do.
  void graph_flying() {
    link.set_graph_armed(true);
    link.on_actuator_command(t);
  }
};

TEST(OffboardLink, ArmBeforeOneSecondOfHeartbeatIsRefused) {
  Fixture f;
  f.advance(500 * kMs);
  std::string reason;
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("more than 1 s"), std::string::npos) << reason;
  EXPECT_EQ(f.link.not_ready(f.t), reason) << "hal_status's ready says what the arm says";
  EXPECT_TRUE(f.out.commands.empty());
}

// A rebooted PX4 heard none of the heartbeat sent before: an arm then would go to PX4 and be
// refused there (TEMPORARILY_REJECTED). The HAL is not ready until PX4 has heard it long enough.
TEST(OffboardLink, APx4RebootRunsTheHeartbeatWarmUpAgain) {
  Fixture f;
  for (int i = 0; i < 20; ++i) f.ready();
  EXPECT_EQ(f.link.not_ready(f.t), "");
  f.link.on_px4_restart(f.t);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  f.advance(500 * kMs);
  std::string reason;
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("heartbeat has run 0.50 s"), std::string::npos) << reason;
  EXPECT_EQ(f.link.not_ready(f.t), reason);
  EXPECT_TRUE(f.out.commands.empty()) << "an arm went to a PX4 that would refuse it";
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  f.advance(700 * kMs);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_EQ(f.link.not_ready(f.t), "");
  f.arm();
}

// Cut off for twice the link's timeout (the agent or the serial link down), PX4 heard none of
// the heartbeat either, and wants a second of it again before offboard. One lost status (PX4 sends
// them at 2 Hz) is a gap of about one timeout, and is not taken for that.
TEST(OffboardLink, ALinkLostForTwiceItsTimeoutRunsTheHeartbeatWarmUpAgain) {
  Fixture f;
  f.ready();
  EXPECT_EQ(f.link.not_ready(f.t), "");
  f.advance(f.link.config.status_timeout_ns + 100 * kMs);
  EXPECT_NE(f.link.not_ready(f.t).find("no vehicle_status"), std::string::npos);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_EQ(f.link.not_ready(f.t), "") << "one status lost";
  f.advance(2 * f.link.config.status_timeout_ns + 100 * kMs);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_NE(f.link.not_ready(f.t).find("heartbeat has run 0.00 s"), std::string::npos)
      << f.link.not_ready(f.t);
  f.ready();
  EXPECT_EQ(f.link.not_ready(f.t), "");
  f.arm();
}

TEST(OffboardLink, HandshakeSendsOffboardThenArmWithPx4Fields) {
  Fixture f;
  f.ready();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  ASSERT_EQ(f.out.commands.size(), 1u);
  const auto& mode = f.out.commands[0];
  EXPECT_EQ(mode.command, Cmd::VEHICLE_CMD_DO_SET_MODE);
  EXPECT_EQ(mode.param1, 1.f);
  EXPECT_EQ(mode.param2, 6.f);
  EXPECT_EQ(mode.target_system, 1);
  EXPECT_EQ(mode.target_component, 1);
  EXPECT_TRUE(mode.from_external);
  EXPECT_FALSE(f.link.flying_allowed());

  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  ASSERT_EQ(f.out.commands.size(), 2u);
  EXPECT_EQ(f.out.commands[1].command, Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM);
  EXPECT_EQ(f.out.commands[1].param1, 1.f);
  EXPECT_TRUE(f.out.acks.empty()) << "the graph's ack waits for PX4's arm ack";

  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t,
                f.out);
  ASSERT_EQ(f.out.acks.size(), 1u);
  EXPECT_EQ(f.out.acks[0].result, msg::ACK_ACCEPTED);
  EXPECT_EQ(f.out.acks[0].command_id, 7u);
  EXPECT_FALSE(f.link.flying_allowed()) << "not before PX4's status says armed in offboard";
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  EXPECT_TRUE(f.link.flying_allowed());
}

TEST(OffboardLink, Px4RefusalBecomesARejectedAckNamingTheResult) {
  Fixture f;
  f.ready();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_DENIED), f.t,
                f.out);
  ASSERT_EQ(f.out.acks.size(), 1u);
  EXPECT_EQ(f.out.acks[0].result, msg::ACK_REJECTED);
  EXPECT_NE(f.out.acks[0].reason.view().find("DENIED"), std::string_view::npos);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kReady);
}

TEST(OffboardLink, MissingAckFailsAfterTheTimeout) {
  Fixture f;
  f.ready();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t + 500 * kMs, f.out);
  f.advance(1100 * kMs);
  ASSERT_EQ(f.out.acks.size(), 1u);
  EXPECT_EQ(f.out.acks[0].result, msg::ACK_FAILED);
}

TEST(OffboardLink, StaleCommandsStopSetpointsAndCommandLandWithinTheDeadline) {
  Fixture f;
  f.ready();
  f.arm();
  f.out.commands.clear();
  for (int i = 0; i < 20; ++i) {
    f.link.on_actuator_command(f.t);
    f.advance(10 * kMs);
  }
  EXPECT_TRUE(f.link.setpoints_allowed());
  const std::uint64_t last = f.t - 10 * kMs;
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  f.advance(40 * kMs);
  EXPECT_TRUE(f.out.commands.empty()) << "within the deadline nothing happens";
  f.advance(30 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_NAV_LAND);
  EXPECT_LE(f.t - last, 50 * kMs + f.link.config.heartbeat_period_ns);
  EXPECT_FALSE(f.link.setpoints_allowed());
  EXPECT_EQ(f.link.hal_failsafe(), msg::FAILSAFE_FALLBACK_LAND);
}

// The service's real-time link: ticked every 5 ms.
LinkConfig ticked_every_5ms() {
  LinkConfig c;
  c.tick_period_ns = 5 * kMs;
  return c;
}

// Armed and flying, with the graph answering every 5 ms up to `f.t`; returns when it last did.
std::uint64_t fly_with_commands(Fixture& f) {
  f.ready();
  f.arm();
  for (int i = 0; i < 20; ++i) {
    f.link.on_actuator_command(f.t);
    f.tick_at(f.t + 5 * kMs);
  }
  f.link.on_actuator_command(f.t);
  f.out.commands.clear();
  return f.t;
}

TEST(OffboardLink, AStallOfTheHalItselfIsNotHeldAgainstTheGraph) {
  Fixture f(ticked_every_5ms());
  const std::uint64_t last = fly_with_commands(f);
  // The process is not run for 60 ms: its timer ticks first when it is, before the commands
  // that came meanwhile are read.
  f.tick_at(last + 65 * kMs);
  EXPECT_TRUE(f.out.commands.empty()) << "a stall of the HAL is not a dead graph";
  EXPECT_TRUE(f.link.flying_allowed());
  EXPECT_EQ(f.link.stalls(), 1u);
  EXPECT_EQ(f.link.stalled_ns(), 60 * kMs);
  for (int i = 0; i < 40; ++i) {
    f.link.on_actuator_command(f.t);
    f.tick_at(f.t + 5 * kMs);
  }
  EXPECT_TRUE(f.out.commands.empty());
  EXPECT_EQ(f.link.stalls(), 1u);
}

TEST(OffboardLink, WithoutTheTickPeriodTheSameStallWouldHaveLanded) {
  Fixture f;  // tick_period_ns 0: ticks follow data, as in lockstep
  const std::uint64_t last = fly_with_commands(f);
  f.tick_at(last + 65 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_NAV_LAND);
  EXPECT_EQ(f.link.stalls(), 0u);
}

TEST(OffboardLink, ADeadGraphStillLandsWithinTwoDeadlinesThoughTheHalStalls) {
  Fixture f(ticked_every_5ms());
  const std::uint64_t last = fly_with_commands(f);  // the graph's last word
  f.tick_at(last + 5 * kMs);
  f.tick_at(last + 70 * kMs);  // 60 ms late: only one deadline of it is excused
  EXPECT_TRUE(f.out.commands.empty());
  while (f.out.commands.empty() && f.t < last + 500 * kMs) f.tick_at(f.t + 5 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_NAV_LAND);
  EXPECT_EQ(f.t, last + 105 * kMs) << "the first tick more than 50 ms past the excused 50 ms";
}

TEST(OffboardLink, ACommandReadBeforeTheLateTickStillLeavesADeadGraphCaughtInTwoDeadlines) {
  Fixture f(ticked_every_5ms());
  const std::uint64_t last = fly_with_commands(f);
  // After the stall the reader runs first and reads one command; then the late tick excuses
  // the stall on top of it, and the graph says nothing more.
  f.link.on_actuator_command(last + 65 * kMs);
  f.tick_at(last + 65 * kMs);
  EXPECT_EQ(f.link.stalls(), 1u);
  while (f.out.commands.empty() && f.t < last + 500 * kMs) f.tick_at(f.t + 5 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.t, last + 65 * kMs + 105 * kMs)
      << "one whole deadline excused past the command read, then the deadline";
}

TEST(OffboardLink, ATickExactlyTwentyMillisecondsLateIsAStall) {
  Fixture f(ticked_every_5ms());
  const std::uint64_t last = fly_with_commands(f);
  f.tick_at(last + 5 * kMs + 19 * kMs);
  EXPECT_EQ(f.link.stalls(), 0u) << "19 ms late is jitter";
  f.link.on_actuator_command(f.t);
  f.tick_at(f.t + 5 * kMs + 20 * kMs);
  EXPECT_EQ(f.link.stalls(), 1u);
  EXPECT_EQ(f.link.stalled_ns(), 20 * kMs);
}

TEST(OffboardLink, TickJitterStaysOnTheGraphsAccount) {
  Fixture f(ticked_every_5ms());
  const std::uint64_t last = fly_with_commands(f);
  f.tick_at(last + 5 * kMs);
  f.tick_at(last + 25 * kMs);  // 15 ms late: under the 20 ms a stall needs
  EXPECT_EQ(f.link.stalls(), 0u);
  while (f.out.commands.empty() && f.t < last + 500 * kMs) f.tick_at(f.t + 5 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.t, last + 55 * kMs) << "the plain deadline: nothing was excused";
}

TEST(OffboardLink, HoldFallbackCommandsLoiter) {
  LinkConfig hold;
  hold.fallback = StaleFallback::kHold;
  Fixture f(hold);
  f.ready();
  f.arm();
  f.out.commands.clear();
  f.advance(100 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_DO_SET_MODE);
  EXPECT_EQ(f.out.commands[0].param2, 4.f);
  EXPECT_EQ(f.out.commands[0].param3, 3.f);
}

TEST(OffboardLink, PilotTakeoverStopsSetpointsUntilExplicitReentry) {
  Fixture f;
  f.ready();
  f.arm();
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kTakenOver);
  EXPECT_FALSE(f.link.setpoints_allowed());
  EXPECT_EQ(f.link.hal_failsafe(), msg::FAILSAFE_PILOT_TAKEOVER);
  // Nor is offboard offered any more: PX4 stops allowing it once the heartbeat is gone.
  EXPECT_FALSE(f.link.offers_offboard());
  EXPECT_FALSE(f.link.heartbeat_due(f.t + 200 * kMs));
  // Staying taken over: neither time nor fresh commands bring the setpoints back.
  f.link.on_actuator_command(f.t);
  f.advance(500 * kMs);
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  EXPECT_FALSE(f.link.setpoints_allowed());
  EXPECT_FALSE(f.link.stopped_setpoints_allowed()) << "NaN would stop the motors in the air";
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_EQ(f.link.not_ready(f.t), "") << "a re-entry may be asked for";

  // Re-entry is the arm sequence again, after the heartbeat has run long enough for PX4.
  f.out.commands.clear();
  f.graph_flying();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  EXPECT_TRUE(f.link.offers_offboard());
  EXPECT_TRUE(f.link.heartbeat_due(f.t));
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_REJECTED) << "one re-entry at a time";
  f.fly_by_pilot(1000 * kMs);
  EXPECT_TRUE(f.out.commands.empty()) << "DO_SET_MODE before PX4 heard the heartbeat 1 s";
  f.fly_by_pilot(200 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_DO_SET_MODE);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t,
                f.out);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive);
  EXPECT_TRUE(f.link.flying_allowed());
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_ACCEPTED) << f.out.acks.back().reason.view();
}

// Re-entries that do not happen leave the link where it was: no heartbeat, still taken over.
TEST(OffboardLink, AReentryPx4RefusesOrThatLosesPx4ReturnsToTakenOver) {
  const auto still_taken_over = [](Fixture& f, const char* why) {
    EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kTakenOver) << why;
    EXPECT_FALSE(f.link.offers_offboard()) << why;
    EXPECT_EQ(f.link.hal_failsafe(), msg::FAILSAFE_PILOT_TAKEOVER) << why;
    ASSERT_FALSE(f.out.acks.empty()) << why;
    EXPECT_NE(f.out.acks.back().result, msg::ACK_ACCEPTED) << why;
  };
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
    f.fly_by_pilot(1200 * kMs);
    ASSERT_EQ(f.out.commands.size(), 1u);
    f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_DENIED), f.t, f.out);
    still_taken_over(f, "PX4 refused offboard");
  }
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
    f.fly_by_pilot(1200 * kMs);
    ASSERT_EQ(f.out.commands.size(), 1u);
    f.out.commands.clear();
    f.fly_by_pilot(1200 * kMs);  // DO_SET_MODE's answer lost, the pilot still flying
    EXPECT_TRUE(f.out.commands.empty()) << "a fallback taken from the pilot on a guess";
    still_taken_over(f, "DO_SET_MODE unanswered");
  }
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
    f.advance(1200 * kMs);  // vehicle_status silent meanwhile: the link is down
    EXPECT_TRUE(f.out.commands.empty()) << "DO_SET_MODE to a PX4 not heard for a second";
    still_taken_over(f, "PX4 went silent during the warm-up");
  }
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
    f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
    f.link.set_sensors_fresh(false);
    f.fly_by_pilot(1200 * kMs);
    EXPECT_TRUE(f.out.commands.empty());
    still_taken_over(f, "PX4's imu stopped during the warm-up");
  }
}

// A pilot flying PX4 in position mode while the HAL is up: no heartbeat, so offboard cannot be
// switched into by mistake; the graph's own arm warms the heartbeat up and then takes over.
TEST(OffboardLink, WithThePilotFlyingTheHeartbeatWaitsForTheGraphsArm) {
  Fixture f;
  f.ready();
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_FALSE(f.link.offers_offboard());
  EXPECT_FALSE(f.link.heartbeat_due(f.t + 200 * kMs));
  EXPECT_EQ(f.link.not_ready(f.t), "");
  std::string reason;
  f.advance(500 * kMs);  // the pilot flies on, with no heartbeat: its warm-up starts over
  f.graph_flying();
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  EXPECT_TRUE(f.link.heartbeat_due(f.t));
  f.advance(500 * kMs);
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_TRUE(f.out.commands.empty()) << "DO_SET_MODE before PX4 heard the heartbeat again";
  f.fly_by_pilot(1200 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_DO_SET_MODE);
}

// PX4 in offboard with no setpoints coming holds the last outputs it had. So a re-entry of an
// airborne PX4 flies the graph's setpoints as soon as PX4 says offboard: after DO_SET_MODE, or
// when the pilot switches back during the warm-up, not only once the arm's formality is answered.
TEST(OffboardLink, AnAirborneReentryFliesFromTheMomentPx4IsInOffboard) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(300 * kMs);
  EXPECT_FALSE(f.link.flying_allowed());
  f.fly_by_pilot(20 * kMs, Status::NAVIGATION_STATE_OFFBOARD);  // the pilot's switch
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kStarting);
  EXPECT_TRUE(f.link.flying_allowed()) << "PX4 in offboard, fed nothing, during the warm-up";
  EXPECT_FALSE(f.link.stopped_setpoints_allowed());
  EXPECT_TRUE(f.out.commands.empty());
  f.fly_by_pilot(1000 * kMs, Status::NAVIGATION_STATE_OFFBOARD);  // the warm-up ends
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_DO_SET_MODE);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  EXPECT_TRUE(f.link.flying_allowed());
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t,
                f.out);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive);
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_ACCEPTED) << f.out.acks.back().reason.view();
}

// The pilot switches back to position mode before DO_SET_MODE: the setpoints stop again, and
// the re-entry ends as a takeover rather than pulling PX4 into offboard against the pilot.
TEST(OffboardLink, APilotWhoLeavesOffboardDuringAReentryKeepsTheVehicle) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(20 * kMs, Status::NAVIGATION_STATE_OFFBOARD);
  EXPECT_TRUE(f.link.flying_allowed());
  f.fly_by_pilot(20 * kMs);
  EXPECT_FALSE(f.link.flying_allowed());
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kTakenOver);
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_FAILED);
  f.fly_by_pilot(1500 * kMs);
  EXPECT_TRUE(f.out.commands.empty()) << "DO_SET_MODE after the pilot took PX4 back";
  EXPECT_FALSE(f.link.offers_offboard());
}

// PX4 flies in offboard, the graph flying it, but the arm's ack is lost: taken as armed, not
// landed by the fallback.
TEST(OffboardLink, AnAirborneReentryWhoseArmAckIsLostIsTakenAsArmed) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(1200 * kMs);
  ASSERT_EQ(f.out.commands.size(), 1u);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  f.out.commands.clear();
  f.fly_by_pilot(1200 * kMs, Status::NAVIGATION_STATE_OFFBOARD);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive);
  EXPECT_TRUE(f.link.flying_allowed());
  EXPECT_TRUE(f.out.commands.empty()) << "a fallback for a lost answer";
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_ACCEPTED);
}

// DO_SET_MODE's answer lost, PX4 says it is in offboard and the graph flies it: the arm, a
// formality, need not be sent. Not on a link gone quiet: then the old status proves nothing.
TEST(OffboardLink, AnAirborneReentryWhoseOffboardAckIsLostIsTakenAsArmedOnlyWithPx4Heard) {
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
    f.fly_by_pilot(1200 * kMs);
    ASSERT_EQ(f.out.commands.size(), 1u);
    f.out.commands.clear();
    f.fly_by_pilot(1200 * kMs, Status::NAVIGATION_STATE_OFFBOARD);
    EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive);
    EXPECT_TRUE(f.out.commands.empty());
    ASSERT_FALSE(f.out.acks.empty());
    EXPECT_EQ(f.out.acks.back().result, msg::ACK_ACCEPTED);
  }
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
    f.fly_by_pilot(300 * kMs, Status::NAVIGATION_STATE_OFFBOARD);  // the pilot's switch
    ASSERT_TRUE(f.link.flying_allowed());
    // PX4 silent from here: its status, and with it the link, goes stale before DO_SET_MODE (sent
    // at the warm-up's end) times out.
    for (int i = 0; i < 190; ++i) {
      f.advance(10 * kMs);
      f.graph_flying();
    }
    ASSERT_EQ(f.out.commands.size(), 2u);
    EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_DO_SET_MODE);
    EXPECT_EQ(f.out.commands[1].command, Cmd::VEHICLE_CMD_NAV_LAND) << "PX4 in offboard, unheard";
    EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kFallback);
    ASSERT_FALSE(f.out.acks.empty());
    EXPECT_EQ(f.out.acks.back().result, msg::ACK_FAILED);
  }
}

// A plain disarm while the graph flies a re-entry is PX4's to judge, as in flight: the setpoints
// flow until PX4 accepts it, and no fallback Land is sent.
TEST(OffboardLink, APlainDisarmDuringAFlyingReentryIsJudgedAsInFlight) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(20 * kMs, Status::NAVIGATION_STATE_OFFBOARD);
  ASSERT_TRUE(f.link.flying_allowed());
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_DISARM, reason), msg::ACK_IN_PROGRESS) << reason;
  EXPECT_TRUE(f.link.flying_allowed());
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_ACCEPTED) << "the re-entry: the graph flies PX4";
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_DENIED), f.t,
                f.out);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive);
  EXPECT_TRUE(f.link.flying_allowed()) << "a refused disarm in the air changes nothing";
}

// While PX4 answers an arm, a plain disarm waits: both are command 400, and the arm's ACCEPTED
// read as the disarm's would report the vehicle disarmed and, in the air, stop its motors. The
// answer takes milliseconds. A kill does not wait.
TEST(OffboardLink, APlainDisarmWaitsForPx4sAnswerToTheArm) {
  const auto refused_then_armed = [](Fixture& f, const char* when) {
    std::string reason;
    f.out = {};
    EXPECT_EQ(f.command(msg::CMD_DISARM, reason), msg::ACK_REJECTED) << when;
    EXPECT_NE(reason.find("busy"), std::string::npos) << when << ": " << reason;
    EXPECT_TRUE(f.out.commands.empty()) << when;
    EXPECT_TRUE(f.out.acks.empty()) << when << ": the arm is not answered for it";
    f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED),
                  f.t, f.out);
    EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive) << when;
    f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
    EXPECT_TRUE(f.link.flying_allowed()) << when << ": armed, not stopped by a misread answer";
  };
  const auto reentry_arm_awaited = [](Fixture& f, bool offboard_heard) {
    ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
    f.fly_by_pilot(1200 * kMs);
    f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
    if (offboard_heard) f.fly_by_pilot(20 * kMs, Status::NAVIGATION_STATE_OFFBOARD);
    ASSERT_EQ(f.link.flying_allowed(), offboard_heard);
  };
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(reentry_arm_awaited(f, true));
    refused_then_armed(f, "a flying re-entry");
  }
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(reentry_arm_awaited(f, false));
    refused_then_armed(f, "a re-entry before PX4's offboard status");
  }
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(f.ground_arm_awaited());
    f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
    refused_then_armed(f, "on the ground");
  }
  {
    Fixture f;
    ASSERT_NO_FATAL_FAILURE(reentry_arm_awaited(f, true));
    std::string reason;
    EXPECT_EQ(f.command(msg::CMD_KILL, reason), msg::ACK_IN_PROGRESS) << reason;
    EXPECT_TRUE(f.link.stopped_setpoints_allowed()) << "a kill stops the motors at once";
  }
}

// A re-entry from the fallback reads PX4 only from statuses heard since its arm: the one from
// before may say offboard though PX4 has gone on to land.
TEST(OffboardLink, AReentryDoesNotFlyOnAStatusFromBeforeItsArm) {
  Fixture f;
  f.ready();
  f.arm();
  f.advance(60 * kMs);  // the graph falls silent: the fallback's Land
  ASSERT_EQ(f.link.phase(), OffboardLink::Phase::kFallback);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_NAV_LAND, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  f.graph_flying();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  EXPECT_FALSE(f.link.flying_allowed()) << "on the status from before the fallback";
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD, 2), f.t, f.out);
  EXPECT_TRUE(f.link.flying_allowed());
}

// The graph disarms during the warm-up: nothing would fly the airborne PX4 in offboard.
TEST(OffboardLink, AGraphThatDisarmsDuringTheWarmUpEndsTheReentry) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(300 * kMs);
  f.link.set_graph_armed(false);
  f.fly_by_pilot(1000 * kMs);
  EXPECT_TRUE(f.out.commands.empty()) << "DO_SET_MODE with the graph disarmed";
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kTakenOver);
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_REJECTED);
  EXPECT_NE(f.out.acks.back().reason.view().find("disarmed or stale"), std::string::npos);
}

// Already flying when the arm's ack comes, the graph's deadline runs on from its last
// command rather than starting again at the ack.
TEST(OffboardLink, AnAirborneReentryKeepsTheGraphsDeadlineRunningThroughTheArmsAck) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(1200 * kMs);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  f.fly_by_pilot(20 * kMs, Status::NAVIGATION_STATE_OFFBOARD);
  const std::uint64_t last_command = f.t;
  f.t += 40 * kMs;
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t,
                f.out);
  ASSERT_EQ(f.link.phase(), OffboardLink::Phase::kActive);
  f.tick_at(last_command + 55 * kMs);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kFallback);
}

// Flying, the graph is watched as in flight: dead, it gets the fallback within the deadline.
TEST(OffboardLink, ADeadGraphDuringAnAirborneReentryGetsTheFallback) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(20 * kMs, Status::NAVIGATION_STATE_OFFBOARD);
  ASSERT_TRUE(f.link.flying_allowed());
  f.fly_by_pilot(70 * kMs, Status::NAVIGATION_STATE_OFFBOARD, false);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kFallback);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_NAV_LAND);
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_FAILED) << "the re-entry, overtaken";
}

// Killed in the air, PX4 still saying armed in offboard is not flying: a new arm is no
// re-entry, and nothing flies before PX4 accepts it.
TEST(OffboardLink, AnArmAfterAKillPx4RefusedIsNoReentry) {
  Fixture f;
  f.ready();
  f.arm();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_KILL, reason), msg::ACK_IN_PROGRESS) << reason;
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_DENIED), f.t,
                f.out);
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  f.graph_flying();
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD, 2), f.t, f.out);
  EXPECT_FALSE(f.link.flying_allowed());
}

// On the ground the arm is no formality: an armed status ahead of its ack flies nothing.
TEST(OffboardLink, OnTheGroundAnArmedStatusAheadOfTheArmsAckFliesNothing) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.ground_arm_awaited());
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  EXPECT_FALSE(f.link.flying_allowed());
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t,
                f.out);
  EXPECT_TRUE(f.link.flying_allowed());
}

// A re-entry PX4 switched to offboard but would not arm has nothing to fly it: the fallback.
TEST(OffboardLink, AReentryWhoseArmPx4RefusesInOffboardFallsBack) {
  Fixture f;
  ASSERT_NO_FATAL_FAILURE(f.taken_over_and_reentering());
  f.fly_by_pilot(1200 * kMs);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  f.out = {};
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_DENIED), f.t,
                f.out);
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.front().result, msg::ACK_REJECTED);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kFallback);
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_NAV_LAND);
  EXPECT_FALSE(f.link.stopped_setpoints_allowed()) << "no NaN to an airborne PX4";
  EXPECT_FALSE(f.link.offers_offboard());
}

// PX4 flown by a pilot, and a graph whose controller refused the arm (its commands say
// disarmed): taken into offboard, its motors would be stopped in the air.
TEST(OffboardLink, AnArmWhilePx4FliesAndTheGraphIsDisarmedIsRefused) {
  Fixture f;
  f.ready();
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  f.link.set_graph_armed(false);
  std::string reason;
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("actuator_command is disarmed"), std::string::npos) << reason;
  EXPECT_TRUE(f.out.commands.empty());
  // Armed, but no longer coming: the graph is as good as dead.
  f.graph_flying();
  f.advance(100 * kMs);
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("stale"), std::string::npos) << reason;
  f.graph_flying();
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
}

TEST(OffboardLink, AfterTheFallbackTheHeartbeatStopsAndItsWarmUpRunsAgainOnTheGround) {
  Fixture f;
  f.ready();
  f.arm();
  f.advance(100 * kMs);  // no actuator_command: the fallback
  ASSERT_EQ(f.link.phase(), OffboardLink::Phase::kFallback);
  EXPECT_FALSE(f.link.offers_offboard());
  EXPECT_FALSE(f.link.heartbeat_due(f.t + 200 * kMs));
  // Landed and disarmed by PX4: the heartbeat comes back, and PX4 must hear it long enough.
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_AUTO_LAND), f.t, f.out);
  ASSERT_EQ(f.link.phase(), OffboardLink::Phase::kReady);
  EXPECT_TRUE(f.link.heartbeat_due(f.t));
  f.advance(500 * kMs);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_AUTO_LAND), f.t, f.out);
  EXPECT_NE(f.link.not_ready(f.t).find("heartbeat has run 0.50 s"), std::string::npos)
      << f.link.not_ready(f.t);
  f.advance(700 * kMs);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_EQ(f.link.not_ready(f.t), "");
}

// A hal-px4 restarted in the air (omni-launch's restart: always) found PX4 armed in offboard and
// fed its heartbeat at once: PX4's offboard-loss failsafe never came, and it held the dead HAL's
// last motor outputs with nothing to change them. Now the link says nothing until PX4's state is
// known, and a flight it did not start gets the fallback.
TEST(OffboardLink, AHalRestartedInFlightFeedsNoHeartbeatAndGivesPx4TheFallbackAtOnce) {
  for (const StaleFallback fallback : {StaleFallback::kLand, StaleFallback::kHold}) {
    LinkConfig config;
    config.fallback = fallback;
    OffboardLink link(config);
    OffboardLink::Outbox out;
    link.plausible();
    link.set_sensors_fresh(true);
    std::uint64_t t = 0;
    for (; t < 300 * kMs; t += kMs) {
      EXPECT_FALSE(link.heartbeat_due(t)) << "a heartbeat before PX4's state is known, t=" << t;
      link.on_tick(t, out);
    }
    link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), t, out);
    EXPECT_EQ(link.phase(), OffboardLink::Phase::kFallback);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(out.commands[0].command, fallback == StaleFallback::kLand
                                           ? Cmd::VEHICLE_CMD_NAV_LAND
                                           : Cmd::VEHICLE_CMD_DO_SET_MODE);
    EXPECT_FALSE(link.flying_allowed());
    EXPECT_FALSE(link.setpoints_allowed());
    for (const std::uint64_t end = t + 2000 * kMs; t < end; t += 10 * kMs) {
      EXPECT_FALSE(link.heartbeat_due(t)) << "t=" << t;
      link.on_tick(t, out);
      link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD, t / 1000), t, out);
    }
    // The graph, still flying, may take it back as after any fallback: an airborne re-entry.
    link.set_graph_armed(true);
    link.on_actuator_command(t);
    std::string reason;
    EXPECT_EQ(link.on_command(graph_command(msg::CMD_ARM), t, reason, out), msg::ACK_IN_PROGRESS)
        << reason;
    EXPECT_TRUE(link.heartbeat_due(t));
  }
}

// The same start with PX4 on the ground: no fallback, and the heartbeat starts with its status.
TEST(OffboardLink, AHalStartedBesideADisarmedPx4StartsItsHeartbeatWithPx4sStatus) {
  OffboardLink link(LinkConfig{});
  OffboardLink::Outbox out;
  link.plausible();
  link.set_sensors_fresh(true);
  EXPECT_FALSE(link.heartbeat_due(0));
  link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_OFFBOARD), 0, out);
  EXPECT_EQ(link.phase(), OffboardLink::Phase::kReady);
  EXPECT_TRUE(out.commands.empty());
  EXPECT_TRUE(link.heartbeat_due(0));
}

// PX4 takes actuator_motors from the bus in any mode, beside its own allocator's: a pilot flying
// in position mode with the HAL up must get no stopped motors from it.
TEST(OffboardLink, StoppedMotorsGoOnlyToADisarmedPx4InOffboard) {
  Fixture f;
  f.ready();
  EXPECT_FALSE(f.link.stopped_setpoints_allowed()) << "disarmed in position mode";
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  EXPECT_FALSE(f.link.stopped_setpoints_allowed()) << "armed by the pilot in position mode";
  EXPECT_FALSE(f.link.offers_offboard()) << "nor a heartbeat to switch into offboard with";
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  EXPECT_TRUE(f.link.stopped_setpoints_allowed());
  f.arm();
  EXPECT_FALSE(f.link.stopped_setpoints_allowed()) << "flying: only the graph's setpoints";
  // A kill stops the motors at once, before PX4 says it has disarmed.
  std::string reason;
  EXPECT_EQ(f.command(msg::CMD_KILL, reason), msg::ACK_IN_PROGRESS) << reason;
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  EXPECT_TRUE(f.link.stopped_setpoints_allowed());
  // Once PX4 has disarmed, the kill is done: a later arm (a pilot's) is not the graph's to stop.
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  EXPECT_FALSE(f.link.stopped_setpoints_allowed());
}

TEST(OffboardLink, RefusedLinkNeverArms) {
  Fixture f;
  f.ready();
  f.link.refuse("sensor_combined timestamps do not advance: needs PX4 v1.16", f.out);
  std::string reason;
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("1.16"), std::string::npos);
  EXPECT_FALSE(f.link.setpoints_allowed());
}

TEST(OffboardLink, WithoutPx4sImuTheArmIsRefusedAndNothingGoesToPx4) {
  Fixture f;
  f.ready();
  EXPECT_EQ(f.link.not_ready(f.t), "");
  f.link.set_sensors_fresh(false);
  std::string reason;
  EXPECT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("sensor_combined"), std::string::npos) << reason;
  EXPECT_EQ(f.link.not_ready(f.t), reason) << "hal_status's ready says what the arm says";
  EXPECT_TRUE(f.out.commands.empty());
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kReady);

  f.link.set_sensors_fresh(true);
  f.arm();

  // A caller that never said whether the IMU is there cannot arm either.
  Fixture untold(LinkConfig{}, false);
  untold.advance(1200 * kMs);
  untold.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), untold.t,
                                untold.out);
  EXPECT_EQ(untold.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("sensor_combined"), std::string::npos) << reason;
}

TEST(OffboardLink, ARefusedOrSilentPx4GivesItsOwnReasonBeforeTheMissingImu) {
  Fixture silent;
  silent.link.set_sensors_fresh(false);
  silent.advance(2200 * kMs);  // no vehicle_status for over a second
  std::string reason;
  EXPECT_EQ(silent.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("vehicle_status_v1"), std::string::npos) << reason;

  Fixture refused;
  refused.link.set_sensors_fresh(false);
  refused.link.refuse("sensor_combined timestamps do not advance: needs PX4 v1.16", refused.out);
  EXPECT_EQ(refused.command(msg::CMD_ARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("timestamps do not advance"), std::string::npos) << reason;

  // Not yet judged plausible: still connecting.
  OffboardLink unchecked{LinkConfig{}};
  OffboardLink::Outbox out;
  unchecked.heartbeat_sent(0);
  unchecked.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), 0, out);
  ASSERT_EQ(unchecked.phase(), OffboardLink::Phase::kConnecting);
  EXPECT_EQ(unchecked.on_command(graph_command(msg::CMD_ARM), 0, reason, out), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("not yet checked"), std::string::npos) << reason;
}

// PX4's clock orders its statuses: an old "disarmed" that arrives late is refused and the
// flight goes on; a newer one still disarms. After a silence as long as the link's timeout
// (PX4 rebooted) any timestamp is taken again.
TEST(OffboardLink, ALateOldStatusDoesNotTakeTheLinkOutOfOffboard) {
  Fixture f;
  f.ready();
  ASSERT_EQ(f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out),
            nullptr);
  f.arm();  // its statuses say the same stamp again, which is no step back
  ASSERT_EQ(f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD, 800'000), f.t,
                                     f.out),
            nullptr);
  const char* late =
      f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL, 400'000), f.t, f.out);
  ASSERT_NE(late, nullptr);
  EXPECT_NE(std::string(late).find("before the previous"), std::string::npos) << late;
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive);
  EXPECT_TRUE(f.link.flying_allowed());
  EXPECT_TRUE(f.link.px4_armed());

  EXPECT_EQ(f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_OFFBOARD, 900'000), f.t,
                                     f.out),
            nullptr);
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kReady) << "a newer disarm is believed";

  f.advance(f.link.config.status_timeout_ns + 100 * kMs);
  ASSERT_FALSE(f.link.link_ok(f.t));
  EXPECT_EQ(
      f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL, 5'000), f.t, f.out),
      nullptr)
      << "a rebooted PX4 starts its clock again";
  EXPECT_TRUE(f.link.link_ok(f.t));
  // Statuses come faster than the link's timeout: a gap up to twice it is no jump.
  EXPECT_EQ(f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL, 1'900'000), f.t,
                                     f.out),
            nullptr);
}

// An ack for another sender's command (a ground station's, same command number) is not ours.
TEST(OffboardLink, AnAckAddressedToAnotherSenderDoesNotAnswerOurs) {
  Fixture f;
  f.ready();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  auto theirs = ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
  theirs.target_system = 255;  // QGroundControl's
  theirs.target_component = 190;
  EXPECT_FALSE(f.link.addressed_to_us(theirs));
  f.link.on_ack(theirs, f.t, f.out);
  ASSERT_EQ(f.out.commands.size(), 1u) << "no arm before PX4 answered our mode change";
  auto other_component = ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
  other_component.target_component = 1;
  f.link.on_ack(other_component, f.t, f.out);
  ASSERT_EQ(f.out.commands.size(), 1u);

  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  ASSERT_EQ(f.out.commands.size(), 2u);
  EXPECT_EQ(f.out.commands[1].command, Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM);
}

// A disarm whose ack timed out, then an arm: the disarm's late ACCEPTED (the same command
// number) is stamped before the arm went out, and does not answer it.
TEST(OffboardLink, ALateAckOfAnEarlierCommandDoesNotAnswerTheNextOne) {
  Fixture f;
  f.ready();
  f.arm();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_DISARM, reason), msg::ACK_IN_PROGRESS) << reason;
  const std::uint64_t disarm_sent = f.t;
  // No answer: the disarm failed. PX4's statuses flow meanwhile, still armed, and so do the
  // graph's commands, which a plain disarm leaves flying until PX4 accepts it.
  const auto flying_for = [&](std::uint64_t dt) {
    for (const std::uint64_t end = f.t + dt; f.t < end;) {
      f.link.on_actuator_command(f.t);
      f.advance(10 * kMs);
    }
  };
  flying_for(500 * kMs);
  f.link.on_vehicle_status(status(true, Status::NAVIGATION_STATE_OFFBOARD), f.t, f.out);
  flying_for(f.link.config.ack_timeout_ns - 400 * kMs);
  ASSERT_FALSE(f.out.acks.empty());
  EXPECT_EQ(f.out.acks.back().result, msg::ACK_FAILED);
  f.link.on_vehicle_status(status(false, Status::NAVIGATION_STATE_POSCTL), f.t, f.out);
  ASSERT_EQ(f.link.phase(), OffboardLink::Phase::kReady) << "PX4 did disarm, only its ack was lost";

  f.out = {};
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out,
                f.t);
  ASSERT_EQ(f.out.commands.size(), 2u);
  const auto late = ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
  f.link.on_ack(late, f.t, f.out, disarm_sent + kMs);
  EXPECT_TRUE(f.out.acks.empty()) << "the disarm's ack answered the arm";
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kStarting);
  f.link.on_ack(late, f.t, f.out, f.t);
  ASSERT_EQ(f.out.acks.size(), 1u);
  EXPECT_EQ(f.out.acks[0].result, msg::ACK_ACCEPTED);
}

// A plain disarm is PX4's to judge: commander refuses it in flight. Until PX4 accepts it the
// graph's setpoints flow; cut at once, a refused disarm would have dropped the vehicle.
TEST(OffboardLink, APlainDisarmStopsTheMotorsOnlyOncePx4AcceptsIt) {
  Fixture f;
  f.ready();
  f.arm();
  f.out = {};
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_DISARM, reason), msg::ACK_IN_PROGRESS);
  EXPECT_TRUE(f.link.flying_allowed()) << "PX4 has not said yet";
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].param1, 0.f);
  EXPECT_EQ(f.out.commands[0].param2, 0.f) << "not forced";
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_DENIED), f.t,
                f.out);
  ASSERT_EQ(f.out.acks.size(), 1u);
  EXPECT_EQ(f.out.acks[0].result, msg::ACK_REJECTED);
  EXPECT_TRUE(f.link.flying_allowed()) << "refused in flight: still flying";
  EXPECT_EQ(f.link.phase(), OffboardLink::Phase::kActive);

  f.out = {};
  ASSERT_EQ(f.command(msg::CMD_DISARM, reason), msg::ACK_IN_PROGRESS);
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t,
                f.out);
  ASSERT_EQ(f.out.acks.size(), 1u);
  EXPECT_EQ(f.out.acks[0].result, msg::ACK_ACCEPTED);
  EXPECT_FALSE(f.link.flying_allowed());
  EXPECT_TRUE(f.link.stopped_setpoints_allowed()) << "NaN from now on, before PX4's status";
}

// A kill stops the motors and tells PX4 even when PX4's vehicle_status has gone quiet (a
// saturated or one-way link). Before, it was answered "no link to PX4" and nothing happened: in
// offboard the setpoints kept flowing on the last status heard.
TEST(OffboardLink, AKillWithPx4sStatusSilentStillStopsTheMotorsAndTellsPx4) {
  Fixture f;
  f.ready();
  f.arm();
  f.out = {};
  f.t += 1500 * kMs;  // no vehicle_status for 1.5 s, past the link's timeout
  std::string reason;
  EXPECT_EQ(f.command(msg::CMD_KILL, reason), msg::ACK_IN_PROGRESS) << reason;
  EXPECT_FALSE(f.link.flying_allowed()) << "motors stop at once";
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM);
  EXPECT_EQ(f.out.commands[0].param1, 0.f);
  EXPECT_EQ(f.out.commands[0].param2, 21196.f) << "forced";
}

// A disarm during the arm's handshake overtakes it, as a kill does; before, it was refused as
// busy and the arm went on to arm PX4.
TEST(OffboardLink, ADisarmDuringTheArmsHandshakeOvertakesIt) {
  Fixture f;
  f.ready();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_ARM, reason), msg::ACK_IN_PROGRESS) << reason;
  f.out = {};
  EXPECT_EQ(f.command(msg::CMD_DISARM, reason), msg::ACK_IN_PROGRESS) << reason;
  ASSERT_EQ(f.out.acks.size(), 1u);
  EXPECT_EQ(f.out.acks[0].result, msg::ACK_FAILED) << "the arm, overtaken";
  ASSERT_EQ(f.out.commands.size(), 1u);
  EXPECT_EQ(f.out.commands[0].command, Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM);
  EXPECT_EQ(f.out.commands[0].param1, 0.f);
  // PX4's late answer to the set-mode step arms nothing.
  f.out = {};
  f.link.on_ack(ack(Cmd::VEHICLE_CMD_DO_SET_MODE, AckC::VEHICLE_CMD_RESULT_ACCEPTED), f.t, f.out);
  EXPECT_TRUE(f.out.commands.empty());
  EXPECT_FALSE(f.link.flying_allowed());
}

// A plain disarm does not overtake a kill on its way: the kill's force stays, and so does its ack.
TEST(OffboardLink, APlainDisarmDoesNotOvertakeAKill) {
  Fixture f;
  f.ready();
  f.arm();
  std::string reason;
  ASSERT_EQ(f.command(msg::CMD_KILL, reason), msg::ACK_IN_PROGRESS) << reason;
  f.out = {};
  EXPECT_EQ(f.command(msg::CMD_DISARM, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("busy"), std::string::npos) << reason;
  EXPECT_TRUE(f.out.acks.empty()) << "the kill is not answered FAILED";
  EXPECT_TRUE(f.out.commands.empty());
}

}  // namespace
}  // namespace omni::hal_px4
