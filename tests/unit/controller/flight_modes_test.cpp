// The flight-mode machine: legal and illegal transitions, arming refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "harness.hpp"
#include "omni/controller/attitude_control.hpp"

namespace omni::controller::test {
namespace {

TEST(FlightModes, StartsDisarmedAndAnswersEveryStateWithAZeroWrench) {
  Harness h;
  for (int i = 0; i < 5; ++i) {
    const auto& out = h.step();
    EXPECT_EQ(out.wrench.hdr.origin_ns, h.state.hdr.origin_ns);
    EXPECT_EQ(out.wrench.hdr.clock_id, h.state.hdr.clock_id);
    EXPECT_EQ(out.wrench.status, msg::WRENCH_DISARMED);
    EXPECT_FALSE(out.wrench.armed);
    EXPECT_EQ(out.wrench.force_frd_n[2], 0.0);
    EXPECT_FALSE(out.has_reference) << "no reference while disarmed";
  }
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
}

TEST(FlightModes, FullFlightThroughEveryMode) {
  Harness h;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_ARMED_IDLE);
  auto out = h.step();
  EXPECT_TRUE(out.wrench.armed);
  EXPECT_EQ(out.wrench.status, msg::WRENCH_ACTIVE);
  EXPECT_TRUE(out.has_reference);
  ASSERT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_TAKEOFF);
  h.hal.on_ground = false;
  h.ctl.on_hal_status(h.hal);
  h.seconds(1.0);
  EXPECT_LT(h.ctl.reference().position_ned_m.z(), 0.0) << "climbing";
  EXPECT_LT(h.ctl.reference().velocity_ned_m_s.z(), 0.0);
  h.set_z(-1.5);
  h.seconds(7.0);
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_NEAR(h.ctl.reference().position_ned_m.z(), -1.5, 1e-9);
  ASSERT_EQ(h.command(msg::CMD_MISSION, 0, mission_path("square.yaml")), msg::ACK_ACCEPTED)
      << h.why();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_MISSION);
  h.seconds(1.0);
  auto st = h.ctl.publish_status();
  EXPECT_EQ(st.waypoint_index, 0);
  EXPECT_EQ(st.waypoint_count, 4u);
  EXPECT_EQ(st.mission_command_id, h.id);
  ASSERT_EQ(h.command(msg::CMD_HOLD), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  st = h.ctl.publish_status();
  EXPECT_EQ(st.waypoint_index, -1) << "an interrupted mission has no current waypoint";
  EXPECT_FALSE(st.mission_complete);
  ASSERT_EQ(h.command(msg::CMD_LAND), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  h.seconds(1.0);
  EXPECT_GT(h.ctl.reference().position_ned_m.z(), -1.5) << "descending";
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  h.hal.on_ground = true;
  h.ctl.on_hal_status(h.hal);
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED) << "touchdown disarms";
  EXPECT_FALSE(h.step().wrench.armed);
}

TEST(FlightModes, TouchdownWithoutTheHalSeesABlockedDescent) {
  Harness h;
  h.fly_to_hold();
  ASSERT_EQ(h.command(msg::CMD_LAND), msg::ACK_ACCEPTED);
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND)
      << "slow at the start of a landing is no touchdown";
  h.seconds(2.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
}

TEST(FlightModes, IllegalTransitionsAreRejectedWithAReason) {
  Harness h;
  EXPECT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_REJECTED);
  EXPECT_EQ(h.why(), "not armed");
  EXPECT_EQ(h.command(msg::CMD_LAND), msg::ACK_REJECTED);
  EXPECT_EQ(h.command(msg::CMD_HOLD), msg::ACK_REJECTED);
  EXPECT_EQ(h.command(msg::CMD_MISSION, 0, mission_path("square.yaml")), msg::ACK_REJECTED);
  EXPECT_EQ(h.command(msg::CMD_OFFBOARD), msg::ACK_REJECTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  // A command refused for the flight's state is no bad input; one asking for what cannot be is.
  const std::uint64_t rejected = h.ctl.rejected_inputs();
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.command(msg::CMD_MISSION, 0, mission_path("square.yaml")), msg::ACK_REJECTED)
      << "a mission starts from hold";
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected);
  EXPECT_EQ(h.command(msg::CMD_TAKEOFF, 50.0), msg::ACK_REJECTED) << "above max altitude";
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 1);
  EXPECT_STREQ(h.ctl.last_rejected_input(), "command");
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_ARMED_IDLE);
  h.fly_to_hold();
  EXPECT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_REJECTED);
  EXPECT_EQ(h.why(), "already flying");
  EXPECT_EQ(h.command(msg::CMD_DISARM), msg::ACK_REJECTED) << "no disarm in flight";
  EXPECT_EQ(h.command(msg::CMD_OFFBOARD), msg::ACK_REJECTED) << "no offboard setpoint yet";
  EXPECT_EQ(h.command(msg::CMD_SET_ALLOCATOR), msg::ACK_UNSUPPORTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
}

TEST(FlightModes, DisarmFromIdleAndKillFromAnywhere) {
  Harness h;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.command(msg::CMD_DISARM), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  h.fly_to_hold();
  EXPECT_EQ(h.command(msg::CMD_KILL), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_KILLED);
  const auto& out = h.step();
  EXPECT_EQ(out.wrench.status, msg::WRENCH_KILL);
  EXPECT_FALSE(out.wrench.armed);
  EXPECT_EQ(out.wrench.force_frd_n[2], 0.0);
  EXPECT_EQ(h.command(msg::CMD_TAKEOFF, 1.0), msg::ACK_REJECTED);
  EXPECT_EQ(h.command(msg::CMD_DISARM), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
}

// The allocator follows one controller by it (a second one started beside the flying one).
TEST(FlightModes, EveryWrenchCarriesTheControllersSourceId) {
  Harness h({}, 0xabcd);
  EXPECT_EQ(h.step().wrench.source_id, 0xabcdu) << "disarmed";
  h.fly_to_hold();
  EXPECT_EQ(h.step().wrench.source_id, 0xabcdu) << "flying";
  h.state.position_ned_m[0] = std::numeric_limits<double>::quiet_NaN();
  const auto& held = h.step();
  ASSERT_NE(h.ctl.last_rejection(), nullptr);
  EXPECT_TRUE(held.wrench.armed) << "the last wrench, held";
  EXPECT_EQ(held.wrench.source_id, 0xabcdu);
}

TEST(FlightModes, OffboardTakesOverAndFallsBackToHoldWhenItsSetpointStops) {
  Harness h;
  h.fly_to_hold();
  msg::TrajectorySetpoint sp;
  sp.position_ned_m[0] = 1.0;
  sp.position_ned_m[2] = -1.5;
  sp.position_valid = sp.velocity_valid = sp.acceleration_valid = true;
  ASSERT_TRUE(h.ctl.on_trajectory_setpoint(sp));
  ASSERT_EQ(h.command(msg::CMD_OFFBOARD), msg::ACK_ACCEPTED) << h.why();
  h.step();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_OFFBOARD);
  EXPECT_EQ(h.ctl.reference().position_ned_m.x(), 1.0);
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
}

// A fixed attitude is flown as given, so an offboard one is bounded as a conventional flight's
// tilt is: 30 degrees of roll is taken, 60 (or the vehicle on its back) refused and counted.
TEST(FlightModes, AnOffboardFixedAttitudeBeyondTheTiltLimitIsRefused) {
  Harness h;
  h.fly_to_hold();
  msg::TrajectorySetpoint sp;
  sp.hdr = {5'000'000'000, 5'000'000'000, 1, 3};
  sp.position_ned_m[2] = -1.5;
  sp.position_valid = true;
  sp.attitude_mode = msg::ATTITUDE_FIXED;
  const auto roll = [&](double deg) {
    const double half = deg * M_PI / 360.0;
    sp.attitude_wxyz = {std::cos(half), std::sin(half), 0.0, 0.0};
    sp.hdr.stamp_ns += 1'000'000;
    return h.ctl.on_trajectory_setpoint(sp);
  };
  EXPECT_TRUE(roll(30.0));
  const auto rejected = h.ctl.rejected_inputs();
  EXPECT_FALSE(roll(60.0));
  EXPECT_FALSE(roll(180.0));
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 2);
  EXPECT_STREQ(h.ctl.last_rejection(), "fixed attitude tilted beyond acceleration.tilt_max_deg");
  ASSERT_EQ(h.command(msg::CMD_OFFBOARD), msg::ACK_ACCEPTED) << h.why();
  h.step();
  EXPECT_NEAR(tilt_of(h.ctl.reference().attitude), 30.0 * M_PI / 180.0, 1e-9)
      << "the last good setpoint is in force";
}

// A setpoint older than the one in force (a replay, a late duplicate) neither moves the
// reference back nor feeds the offboard timeout; a sender on a new clock starts over.
TEST(FlightModes, AnOffboardSetpointOlderThanTheOneInForceIsRefused) {
  Harness h;
  h.fly_to_hold();
  msg::TrajectorySetpoint sp;
  sp.hdr = {5'000'000'000, 5'000'000'000, 1, 3};
  sp.position_ned_m[0] = 1.0;
  sp.position_ned_m[2] = -1.5;
  sp.position_valid = true;
  ASSERT_TRUE(h.ctl.on_trajectory_setpoint(sp));
  ASSERT_EQ(h.command(msg::CMD_OFFBOARD), msg::ACK_ACCEPTED) << h.why();
  h.step();
  const auto rejected = h.ctl.rejected_inputs();
  msg::TrajectorySetpoint old = sp;
  old.hdr.stamp_ns -= 1'000'000;
  old.position_ned_m[0] = -1.0;
  EXPECT_FALSE(h.ctl.on_trajectory_setpoint(old));
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 1);
  h.step();
  EXPECT_EQ(h.ctl.reference().position_ned_m.x(), 1.0);
  msg::TrajectorySetpoint far = sp;
  far.hdr.stamp_ns = 1'000'000'000'000'000'000ULL;
  EXPECT_FALSE(h.ctl.on_trajectory_setpoint(far)) << "a stamp from the far future";
  msg::TrajectorySetpoint next = sp;
  next.hdr.stamp_ns += 1'000'000;
  next.position_ned_m[0] = 0.5;
  EXPECT_TRUE(h.ctl.on_trajectory_setpoint(next));
  msg::TrajectorySetpoint other = next;
  other.hdr = {1'000, 1'000, 1, 4};
  EXPECT_TRUE(h.ctl.on_trajectory_setpoint(other)) << "another clock, another sender";
  h.step();
  EXPECT_EQ(h.ctl.reference().position_ned_m.x(), 0.5);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_OFFBOARD);
}

TEST(FlightModes, ControlModeChangesOnTheGroundOrInHoldOnly) {
  Harness h;
  EXPECT_EQ(h.command(msg::CMD_SET_MODE, msg::CONTROL_MODE_CONVENTIONAL), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.ctl.control_mode(), msg::CONTROL_MODE_CONVENTIONAL);
  EXPECT_EQ(h.command(msg::CMD_SET_MODE, 7), msg::ACK_REJECTED);
  h.fly_to_hold();
  EXPECT_EQ(h.command(msg::CMD_SET_MODE, msg::CONTROL_MODE_OMNI), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.step().wrench.control_mode, msg::CONTROL_MODE_OMNI);
  ASSERT_EQ(h.command(msg::CMD_MISSION, 0, mission_path("square.yaml")), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.command(msg::CMD_SET_MODE, msg::CONTROL_MODE_CONVENTIONAL), msg::ACK_REJECTED);
  EXPECT_EQ(h.ctl.control_mode(), msg::CONTROL_MODE_OMNI);
}

// Each refusal on its own: everything else is fine.
TEST(FlightModes, ArmingIsRefusedWithTheReason) {
  {
    Harness h;
    h.state.status = msg::ESTIMATE_DEGRADED;
    h.step();
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_REJECTED);
    EXPECT_EQ(h.why(), "estimate not ok (degraded)");
  }
  {
    Harness h;
    h.hal.ready = false;
    h.ctl.on_hal_status(h.hal);
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_REJECTED);
    EXPECT_EQ(h.why(), "HAL not ready");
  }
  {
    Harness h;
    h.hal.on_ground = false;
    h.ctl.on_hal_status(h.hal);
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_REJECTED);
    EXPECT_EQ(h.why(), "vehicle not on the ground");
  }
  {
    Harness h;
    msg::Health other;
    other.service.assign("allocator");
    other.schema_hash.assign("deadbeef");
    h.ctl.on_health(other);
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_REJECTED);
    EXPECT_NE(h.why().find("schema hash mismatch: allocator"), std::string::npos) << h.why();
    other.hdr.stamp_ns = 2'000'000'000;
    other.schema_hash.assign(msg::schema_hash());
    h.ctl.on_health(other);
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
    ASSERT_EQ(h.command(msg::CMD_DISARM), msg::ACK_ACCEPTED) << h.why();
    // A late health of its old process, stamped before, does not bring the mismatch back.
    const std::uint64_t rejected = h.ctl.rejected_inputs();
    other.hdr.stamp_ns = 1'000'000'000;
    other.schema_hash.assign("deadbeef");
    h.ctl.on_health(other);
    EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 1);
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  }
  {
    // A flood of made-up service names fills the table; a real service with another schema,
    // heard after it, is still checked.
    Harness h;
    msg::Health fake;
    fake.schema_hash.assign(msg::schema_hash());
    for (int i = 0; i < 200; ++i) {
      fake.service.assign("fake-" + std::to_string(i));
      h.ctl.on_health(fake);
    }
    h.step(1);
    msg::Health other;
    other.service.assign("estimator");
    other.schema_hash.assign("deadbeef");
    h.ctl.on_health(other);
    // and it is not forgotten while the flood goes on.
    for (int i = 200; i < 400; ++i) {
      fake.service.assign("fake-" + std::to_string(i));
      h.ctl.on_health(fake);
    }
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_REJECTED);
    EXPECT_NE(h.why().find("schema hash mismatch: estimator"), std::string::npos) << h.why();
  }
  {
    // A table full of services with another schema has no room for a newcomer, which holds
    // arming back too, until the table has room again.
    Harness h;
    msg::Health other;
    other.schema_hash.assign("deadbeef");
    for (int i = 0; i < 64; ++i) {
      other.service.assign("old-" + std::to_string(i));
      h.ctl.on_health(other);
    }
    h.seconds(3.0);
    other.service.assign("newcomer");
    h.ctl.on_health(other);  // no room: all 64 are fresh mismatches
    h.seconds(2.5);          // the 64 unheard for 5.5 s, the newcomer 2.5 s ago
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_REJECTED);
    EXPECT_EQ(h.why(), "more services heard than the schema check holds (64)");
    h.seconds(3.0);
    EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  }
  {
    Controller fresh(x500(), {}, msg::schema_hash());
    msg::Command arm;
    arm.kind = msg::CMD_ARM;
    const char* why = nullptr;
    EXPECT_EQ(fresh.judge(arm, why), msg::ACK_REJECTED);
    EXPECT_STREQ(why, "no vehicle_state received yet");
  }
}

TEST(FlightModes, StatusGoesOutOnEveryChangeAndAtTenHertz) {
  Harness h;
  h.step(200);
  int due = 0;
  for (int i = 0; i < 1000; ++i) due += h.step().status_due ? 1 : 0;
  EXPECT_EQ(due, 10);
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED);
  EXPECT_TRUE(h.ctl.status_dirty());
  const auto st = h.ctl.publish_status();
  EXPECT_EQ(st.flight_mode, msg::FLIGHT_ARMED_IDLE);
  EXPECT_FALSE(h.ctl.status_dirty());
  EXPECT_EQ(h.ctl.describe(), "ARMED_IDLE omni");
}

// The HAL may refuse an arm the controller took (no actuator_command yet, an actuator test): the
// controller does not stay armed alone, to take off against still motors.
TEST(FlightModes, AnArmTheHalDoesNotFollowIsTakenBack) {
  Harness h;
  h.hal_follows_arm = false;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  ASSERT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
  h.seconds(2.9);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_TAKEOFF);
  h.seconds(0.2);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  EXPECT_FALSE(h.step().wrench.armed);
  // A sender that retries the arm while the HAL refuses restarts the wait.
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  h.seconds(2.5);
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  EXPECT_EQ(h.why(), "already armed");
  h.seconds(2.5);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_ARMED_IDLE);
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  // Followed, the same arm stands.
  h.hal_follows_arm = true;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  h.seconds(5.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_ARMED_IDLE);
}

// A take-off asked before the HAL has armed (a client that does not wait for hal_status.armed;
// hal-px4 takes up to 2 s) waits for the motors: started against still rotors, the climb's
// integrators wound up, and the first demand once they turned was 1.4 times hover.
// A HAL that restarts (a crash the launcher brings back) before it has said armed: the new one,
// on a new clock, says disarmed. The controller follows it onto its clock, and takes back the
// arm it never followed, rather than stay armed refusing every state on the new clock.
TEST(FlightModes, ANewHalThatNeverArmedHasTheArmTakenBack) {
  for (const bool takeoff : {false, true}) {
    SCOPED_TRACE(takeoff ? "taking off" : "armed idle");
    Harness h;
    h.hal_follows_arm = false;
    ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
    if (takeoff) {
      ASSERT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
    }
    h.seconds(0.5);
    h.hal.hdr.clock_id += 1;
    h.hal.hdr.stamp_ns = 1'000'000;
    ASSERT_TRUE(h.take_over(h.hal));
    h.state.hdr.stamp_ns = h.hal.hdr.stamp_ns;
    const std::uint64_t rejected = h.ctl.rejected_inputs();
    h.seconds(2.4);
    EXPECT_EQ(h.ctl.rejected_inputs(), rejected) << "the new clock's states are taken";
    EXPECT_NE(h.ctl.flight_mode(), msg::FLIGHT_DISARMED) << "within the arm's wait";
    h.seconds(0.2);
    EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
    EXPECT_FALSE(h.step().wrench.armed);
  }
}

// A restarted hal-px4 says "disarmed, on the ground" until PX4's first status, with its link not
// yet up, while PX4 flies on: that is no disarm. Once it hears PX4 it says what PX4 says.
// What a hal-px4 just restarted says until PX4's first status: its own defaults, on a new clock.
msg::HalStatus restarted_hal_px4(const msg::HalStatus& before) {
  msg::HalStatus s = before;
  s.hdr.clock_id += 1;
  s.armed = false;
  s.on_ground = true;
  s.link_ok = false;
  return s;
}

TEST(FlightModes, AHalThatDoesNotHearItsVehicleCannotDisarmTheFlight) {
  Harness h;
  h.fly_to_hold();
  msg::HalStatus restarted = restarted_hal_px4(h.hal);
  ASSERT_TRUE(h.take_over(restarted));
  EXPECT_NE(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  EXPECT_TRUE(h.step().wrench.armed);
  // Its "on the ground" is no touchdown either, through the landing its silent link brings
  // (0.5 s of it was one; the estimate's own touchdown needs a second of descent first).
  h.hal = restarted;
  h.state.hdr.clock_id = restarted.hdr.clock_id;
  h.seconds(0.9);
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  EXPECT_NE(h.ctl.flight_mode(), msg::FLIGHT_DISARMED) << "a metre up";
  EXPECT_TRUE(h.step().wrench.armed);

  // Once it hears PX4, it says what PX4 says: still armed, and the flight goes on; had PX4
  // disarmed meanwhile, the controller disarms with it.
  msg::HalStatus heard = restarted;
  heard.link_ok = true;
  heard.armed = true;
  heard.on_ground = false;
  heard.hdr.stamp_ns = h.state.hdr.stamp_ns;
  ASSERT_TRUE(h.ctl.on_hal_status(heard));
  EXPECT_TRUE(h.step().wrench.armed);
  heard.armed = false;
  heard.hdr.stamp_ns = h.state.hdr.stamp_ns;
  ASSERT_TRUE(h.ctl.on_hal_status(heard));
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
}

// PX4 disarmed while hal-px4 was down: the restarted one's first word that hears PX4 says so,
// and the controller, last told armed by the old one, disarms.
TEST(FlightModes, ADisarmWhileTheHalWasDownIsFollowedOnceTheNewOneHearsTheVehicle) {
  Harness h;
  h.fly_to_hold();
  msg::HalStatus restarted = restarted_hal_px4(h.hal);
  ASSERT_TRUE(h.take_over(restarted));
  ASSERT_NE(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  restarted.link_ok = true;  // PX4 heard: disarmed
  restarted.hdr.stamp_ns += 1'000'000;
  ASSERT_TRUE(h.ctl.on_hal_status(restarted));
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
}

TEST(FlightModes, ATakeoffWaitsForTheHalToArmTheMotors) {
  Harness h;
  h.hal_follows_arm = false;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  ASSERT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
  const double hover_n = 2.045 * 9.80665;
  h.seconds(2.5);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_TAKEOFF);
  h.hal.armed = true;
  h.ctl.on_hal_status(h.hal);
  const double first = -h.step().wrench.force_frd_n[2];
  EXPECT_LT(first, 1.1 * hover_n) << "a hover demand, not a wound-up climb";
  EXPECT_GT(first, 0.9 * hover_n);
  h.seconds(1.0);
  EXPECT_GT(-h.step().wrench.force_frd_n[2], hover_n) << "then it climbs";
}

// Flying, a HAL that falls silent is not taken for one that refused the arm: its silence is
// the HAL failsafe's, a landing, never motors stopped in the air.
TEST(FlightModes, AHalSilentSinceTheArmBringsALandingNotADisarm) {
  Harness h;
  h.hal_follows_arm = false;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  ASSERT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
  // Its last word, before it would have said armed: lifting off. Then nothing.
  h.hal.on_ground = false;
  h.ctl.on_hal_status(h.hal);
  h.set_z(-1.0);
  h.send_hal = false;
  h.seconds(3.1);  // past the HAL's 3 s to arm, and the failsafe's 2 s of silence
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_HAL);
}

// A HAL silent from the take-off on: its last status said "on the ground", which the landing
// its silence brings must not take for a touchdown while the vehicle is still up.
TEST(FlightModes, ASilentHalsLastOnTheGroundIsNoTouchdown) {
  Harness h;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  h.ctl.on_hal_status(h.hal);  // armed, on the ground: its last word
  ASSERT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
  h.send_hal = false;
  h.set_z(-1.0);
  h.seconds(2.8);  // the failsafe's landing from 2 s; a touchdown would take 0.5 s
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_HAL);
  // Nor is it leave to disarm: a metre up, that would stop the motors.
  EXPECT_EQ(h.command(msg::CMD_DISARM), msg::ACK_REJECTED);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  EXPECT_TRUE(h.step().wrench.armed);
}

TEST(FlightModes, WhenTheHalDisarmsInFlightTheControllerDisarmsToo) {
  Harness h;
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  ASSERT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
  h.hal.on_ground = false;
  h.hal.armed = false;  // not yet: the HAL's ack may come after ours
  h.ctl.on_hal_status(h.hal);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_TAKEOFF) << "a HAL not yet armed is no disarm";
  h.hal.armed = true;
  h.ctl.on_hal_status(h.hal);
  h.seconds(1.0);
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_TAKEOFF);
  h.hal.armed = false;  // its fallback landing ended, say
  h.hal.on_ground = true;
  h.ctl.on_hal_status(h.hal);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  EXPECT_TRUE(h.ctl.status_dirty());
  EXPECT_FALSE(h.step().wrench.armed);
  EXPECT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << "a new arm works: " << h.why();
}

// A second HAL started on the flying one's domain (hal-sim run by hand beside the vehicle's) says
// "disarmed, on the ground" on its own clock, between the first one's statuses. Followed, that
// disarmed the flight in the air. It is refused and counted, the flight goes on, and no arm is
// taken while it speaks; once it has been silent a second, arming works again.
TEST(FlightModes, ASecondHalBesideTheFlyingOneIsRefusedAndCannotDisarmIt) {
  Harness h;
  h.fly_to_hold();
  msg::HalStatus other = h.hal;
  other.hdr.clock_id = h.hal.hdr.clock_id + 1;
  other.armed = false;
  other.on_ground = true;
  const std::uint64_t rejected = h.ctl.rejected_inputs();
  for (int i = 0; i < 20; ++i) {
    h.step(50);
    other.hdr.stamp_ns = h.state.hdr.stamp_ns;  // between two of the first HAL's
    EXPECT_FALSE(h.ctl.on_hal_status(other)) << i;
    h.step(50);
  }
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 20);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_TRUE(h.step().wrench.armed);
  // The flying HAL's status stands still for 0.8 s (a stall of that stream alone) while the
  // second one's goes on: a run wide enough, but the states are still on the first HAL's clock.
  h.send_hal = false;
  for (int i = 0; i < 4; ++i) {
    h.step(100);
    other.hdr.stamp_ns = h.state.hdr.stamp_ns;
    EXPECT_FALSE(h.ctl.on_hal_status(other)) << i;
  }
  // Nor when the estimator answers the second HAL's imu (lockstep) with uninitialised states on
  // its clock: those carry no estimate, and are not the estimator following it.
  for (int i = 0; i < 4; ++i) {
    h.step(100);
    msg::VehicleState unestimated{};
    unestimated.hdr = {h.state.hdr.stamp_ns, h.state.hdr.stamp_ns, 1, other.hdr.clock_id};
    unestimated.status = msg::ESTIMATE_UNINITIALISED;
    unestimated.attitude_wxyz[0] = 1.0;
    h.ctl.on_state(unestimated, nullptr);
    other.hdr.stamp_ns = h.state.hdr.stamp_ns;
    EXPECT_FALSE(h.ctl.on_hal_status(other)) << i;
  }
  h.send_hal = true;
  h.step(200);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_TRUE(h.step().wrench.armed);

  Harness ground;
  other.hdr.clock_id = ground.hal.hdr.clock_id + 1;
  for (int i = 0; i < 5; ++i) {
    ground.step(50);
    other.hdr.stamp_ns = ground.state.hdr.stamp_ns;
    EXPECT_FALSE(ground.ctl.on_hal_status(other));
    ground.step(50);
  }
  EXPECT_EQ(ground.command(msg::CMD_ARM), msg::ACK_REJECTED);
  EXPECT_EQ(ground.why(), "a second HAL is on the domain: stop one of them");
  ground.seconds(1.1);
  EXPECT_EQ(ground.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << ground.why();
}

// Stamps are monotonic for hal_status too: an old "disarmed, on the ground" that arrives late
// must not disarm a flight. A new clock_id is a new HAL and starts over.
TEST(FlightModes, AnOldHalStatusArrivingLateIsRefused) {
  Harness h;
  h.fly_to_hold();
  const std::uint64_t rejected = h.ctl.rejected_inputs();
  msg::HalStatus old = h.hal;
  old.hdr.stamp_ns -= 300'000'000;
  old.armed = false;
  old.on_ground = true;
  EXPECT_FALSE(h.ctl.on_hal_status(old));
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 1);
  h.step();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_TRUE(h.ctl.on_hal_status(h.hal)) << "the same stamp again is no step back";

  msg::HalStatus swapped = old;
  swapped.hdr.clock_id = h.hal.hdr.clock_id + 1;
  EXPECT_TRUE(h.take_over(swapped));
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED)
      << "a new HAL that says disarmed is believed";
}

}  // namespace
}  // namespace omni::controller::test
