// The failsafe ladder on synthetic inputs: degraded, lost, stale hal, link,
// battery, geofence, kill; and bad input keeping the last valid behaviour.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "harness.hpp"

namespace omni::controller::test {
namespace {

TEST(Failsafe, DegradedHoldsThenLands) {
  Harness h;
  h.fly_to_hold();
  ASSERT_EQ(h.command(msg::CMD_MISSION, 0, mission_path("square.yaml")), msg::ACK_ACCEPTED);
  h.state.status = msg::ESTIMATE_DEGRADED;
  h.seconds(0.1);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_MISSION) << "a short dropout is ridden out";
  h.seconds(0.2);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_DEGRADED_HOLD);
  EXPECT_EQ(h.step().wrench.status, msg::WRENCH_FAILSAFE);
  EXPECT_EQ(h.command(msg::CMD_MISSION, 0, mission_path("square.yaml")), msg::ACK_REJECTED)
      << "latched";
  // Neither the control mode nor a gain changes under a failsafe: the hold it chose stays the one
  // flown.
  EXPECT_EQ(h.command(msg::CMD_SET_MODE, msg::CONTROL_MODE_CONVENTIONAL), msg::ACK_REJECTED);
  EXPECT_EQ(h.command(msg::CMD_SET_PARAM, 1.2, "velocity.xy_p"), msg::ACK_REJECTED);
  EXPECT_NE(h.why().find("failsafe active"), std::string::npos) << h.why();
  h.seconds(5.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_DEGRADED_HOLD);
}

TEST(Failsafe, LostLandsAtAFixedRateWithoutThePositionLoop) {
  Harness h;
  h.fly_to_hold();
  h.state.status = msg::ESTIMATE_LOST;
  h.state.position_ned_m[0] = 30.0;  // a lost estimate's position means nothing
  h.step();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_LOST_LAND);
  const auto& ref = h.ctl.reference();
  EXPECT_FALSE(ref.position_valid);
  EXPECT_DOUBLE_EQ(ref.velocity_ned_m_s.z(), h.ctl.config().lost_descent_m_s);
  EXPECT_EQ(ref.velocity_ned_m_s.x(), 0.0);
  // Level attitude, whatever the position: no lateral demand from the 30 m.
  EXPECT_NEAR(h.ctl.cascade().output().accel_sp_ned.x(), 0.0, 1e-9);
  EXPECT_EQ(h.command(msg::CMD_HOLD), msg::ACK_REJECTED);
  EXPECT_EQ(h.command(msg::CMD_LAND), msg::ACK_ACCEPTED);
  h.hal.on_ground = true;
  h.ctl.on_hal_status(h.hal);
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
}

// The estimator restarted in the air (a gap in the imu) and has no pose to start again from: its
// states are filler, zero velocity and an identity attitude. The landing must not take that for a
// vehicle standing still (it would disarm in the air), wind its thrust down against a velocity
// that never moves, or turn the vehicle to a yaw the filler never shows.
TEST(Failsafe, WithNoEstimateAtAllTheLandingIsBlindAndOnlyTheHalEndsIt) {
  Harness h;
  const double yaw = 1.0;
  h.state.attitude_wxyz[0] = std::cos(yaw / 2);
  h.state.attitude_wxyz[3] = std::sin(yaw / 2);
  h.fly_to_hold();
  const double hover = derive_limits(x500()).hover_thrust_n;
  const auto thrust = [&] { return -h.ctl.cascade().output().force_ned_n.z(); };
  const double held = thrust();
  h.state.status = msg::ESTIMATE_UNINITIALISED;
  h.state.attitude_wxyz[0] = 1.0;
  h.state.attitude_wxyz[3] = 0.0;
  for (double& p : h.state.position_ned_m) p = 0.0;
  h.step();
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  ASSERT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_LOST_LAND);
  h.seconds(0.5);
  const double early = thrust();
  EXPECT_LT(early, held) << "it descends";
  EXPECT_GT(early, held - 0.1 * hover) << "gently";
  const double yaw_torque = h.step().wrench.torque_frd_nm[2];
  for (int k = 0; k < 10; ++k) {
    const auto& w = h.step(500).wrench;
    ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND) << "no touchdown in the air, at " << k;
    EXPECT_TRUE(w.armed);
    EXPECT_NEAR(h.ctl.cascade().output().rate_sp.z(), 0.0, 1e-9)
        << "no turn towards the yaw from before";
    EXPECT_NEAR(w.torque_frd_nm[2], yaw_torque, 1e-6);
  }
  EXPECT_NEAR(thrust(), early, 1e-3 * hover) << "the thrust does not wind down into a fall";
  h.hal.on_ground = true;
  h.ctl.on_hal_status(h.hal);
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED) << "the HAL's word ends it";
}

TEST(Failsafe, StaleHalStatusLands) {
  Harness h;
  h.fly_to_hold();
  h.send_hal = false;
  h.seconds(1.5);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_HAL);
}

TEST(Failsafe, LinkLossAndLowBatteryLand) {
  {
    Harness h;
    h.fly_to_hold();
    h.hal.link_ok = false;
    h.ctl.on_hal_status(h.hal);
    h.step();
    EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
    EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_HAL);
  }
  {
    Harness h;
    h.fly_to_hold();
    h.hal.battery_remaining = 0.1;
    h.ctl.on_hal_status(h.hal);
    h.step();
    EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
    EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_HAL);
  }
}

TEST(Failsafe, GeofenceBreachHoldsInsideThenLands) {
  Harness h;
  h.fly_to_hold();
  h.state.position_ned_m[0] = 5.5;  // the x500 fence ends at 5 m
  h.step();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_GEOFENCE);
  EXPECT_LT(h.ctl.reference().position_ned_m.x(), 5.0) << "the hold point is inside the fence";
  h.seconds(3.1);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
}

// A failsafe steps up, never down: a landing that drifts over the fence's edge goes on landing,
// where the breach used to stop it for a three-second hold in the air.
TEST(Failsafe, ABreachWhileLandingDoesNotStopTheLanding) {
  Harness h;
  h.fly_to_hold();
  h.state.position_ned_m[0] = 4.9;  // near the x500 fence's edge at 5 m
  h.step(100);
  ASSERT_EQ(h.command(msg::CMD_LAND), msg::ACK_ACCEPTED);
  h.step(200);
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND);
  h.state.position_ned_m[0] = 5.3;  // drifted over it
  for (int i = 0; i < 10; ++i) {
    h.step(100);
    ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_LAND) << "after " << (i + 1) * 100 << " ms";
    // Still descending: the reference below the vehicle, moving down.
    EXPECT_GT(h.ctl.reference().velocity_ned_m_s.z(), 0.0);
    EXPECT_GT(h.ctl.reference().position_ned_m.z(), h.state.position_ned_m[2]);
  }
  EXPECT_NE(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_GEOFENCE);
}

TEST(Failsafe, AltitudeAndSpeedLimitsAreBreaches) {
  {
    ControllerConfig c;
    c.max_altitude_m = 2.0;
    Harness h(c);
    h.fly_to_hold();
    h.set_z(-1.9);
    h.step();
    EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_NONE) << "inside both limits";
    h.set_z(-2.1);  // inside the fence, above the altitude limit
    h.step();
    EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_GEOFENCE);
    EXPECT_GT(h.ctl.reference().position_ned_m.z(), -2.0) << "holds below the limit";
  }
  {
    Harness h;
    h.fly_to_hold();
    h.state.velocity_ned_m_s[0] = 3.5;
    h.step();
    EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_GEOFENCE);
  }
}

TEST(Failsafe, KillStopsTheMotorsFromAnyFlyingMode) {
  Harness h;
  h.fly_to_hold();
  ASSERT_EQ(h.command(msg::CMD_MISSION, 0, mission_path("square.yaml")), msg::ACK_ACCEPTED);
  h.state.status = msg::ESTIMATE_DEGRADED;
  h.seconds(0.5);
  ASSERT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_DEGRADED_HOLD);
  EXPECT_EQ(h.command(msg::CMD_KILL), msg::ACK_ACCEPTED);
  const auto& out = h.step();
  EXPECT_EQ(out.wrench.status, msg::WRENCH_KILL);
  EXPECT_FALSE(out.wrench.armed);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_NONE);
}

TEST(Failsafe, BadStatesAreRejectedAndTheLastWrenchHeld) {
  Harness h;
  h.fly_to_hold();
  const msg::WrenchSetpoint good = h.step().wrench;
  ASSERT_LT(good.force_frd_n[2], -10.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto before = h.ctl.rejected_inputs();
  for (int field = 0; field < 4; ++field) {
    msg::VehicleState bad = h.state;
    bad.hdr.stamp_ns += 1'000'000;
    bad.hdr.origin_ns = bad.hdr.stamp_ns;
    if (field == 0) bad.position_ned_m[0] = nan;
    if (field == 1) bad.velocity_ned_m_s[2] = inf;
    if (field == 2) bad.attitude_wxyz[0] = 0.5;  // not unit
    if (field == 3) bad.angular_velocity_frd_rad_s[1] = 1e6;
    const auto& out = h.ctl.on_state(bad, nullptr);
    EXPECT_EQ(out.wrench.hdr.origin_ns, bad.hdr.origin_ns) << "still one answer per state";
    EXPECT_EQ(out.wrench.force_frd_n[2], good.force_frd_n[2]);
    EXPECT_TRUE(out.wrench.armed);
  }
  EXPECT_EQ(h.ctl.rejected_inputs(), before + 4);
  msg::VehicleState old = h.state;  // not newer than the last accepted state
  h.ctl.on_state(old, nullptr);
  EXPECT_EQ(h.ctl.rejected_inputs(), before + 5);
  EXPECT_STREQ(h.ctl.last_rejection(), "stamp not increasing");
  EXPECT_STREQ(h.ctl.last_rejected_input(), "vehicle_state");
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
}

// An estimator that only sends garbage is a dead one: past the bound the controller stops
// answering, so the HAL's watchdog lands the vehicle, rather than flying its last wrench open
// loop for ever. One good state brings the answers back.
TEST(Failsafe, TheHoldOfTheLastWrenchEndsAfterABoundedRunOfBadStates) {
  Harness h;
  h.fly_to_hold();
  for (int n = 1; n <= Controller::kHoldRejectedStates; ++n) {
    ASSERT_TRUE(h.bad_step().answer) << "state " << n;
  }
  for (int n = 0; n < 3; ++n) EXPECT_FALSE(h.bad_step().answer);
  const auto& out = h.step();
  EXPECT_TRUE(out.answer);
  EXPECT_TRUE(out.wrench.armed);
  EXPECT_EQ(out.wrench.hdr.origin_ns, h.state.hdr.origin_ns);
}

// The silence lasts only while there is a flight to hand over: once the HAL has landed and
// disarmed (its hal_status says so), bad states are answered again, with the zero wrench, so a
// lockstep loop does not wait out a timeout at every step from then on.
TEST(Failsafe, OnceTheHalHasDisarmedBadStatesAreAnsweredAgain) {
  Harness h;
  h.fly_to_hold();
  for (int n = 0; n < Controller::kHoldRejectedStates; ++n) h.bad_step();
  ASSERT_FALSE(h.bad_step().answer);
  h.hal.armed = false;
  h.hal.on_ground = true;
  ASSERT_TRUE(h.ctl.on_hal_status(h.hal));
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  for (int n = 0; n < 3 * Controller::kHoldRejectedStates; ++n) {
    const auto& out = h.bad_step();
    ASSERT_TRUE(out.answer) << "state " << n;
    ASSERT_FALSE(out.wrench.armed);
    ASSERT_EQ(out.wrench.status, msg::WRENCH_DISARMED);
    ASSERT_EQ(out.wrench.force_frd_n[2], 0.0);
  }
}

// Armed by the controller but not by the HAL (an arm it refused, or not yet followed), there is
// no flight to hand over: bad states go on being answered, so a lockstep loop is not stalled.
TEST(Failsafe, WithMotorsTheHalHasNotArmedBadStatesAreStillAnswered) {
  Harness h;
  h.hal_follows_arm = false;
  h.step();
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  for (int n = 0; n < 3 * Controller::kHoldRejectedStates; ++n) {
    ASSERT_TRUE(h.bad_step().answer) << "state " << n;
  }
}

// Disarmed by the HAL mid-run, then armed again while the states are still bad: what is held is
// the idle wrench, never the flight's hover wrench from before.
TEST(Failsafe, ARearmDuringBadStatesNeverAnswersWithTheOldFlightsWrench) {
  Harness h;
  h.fly_to_hold();
  for (int n = 0; n < 10; ++n) h.bad_step();
  h.hal.armed = false;
  h.hal.on_ground = true;
  ASSERT_TRUE(h.ctl.on_hal_status(h.hal));
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  h.command(msg::CMD_ARM);  // refused or not, no flight wrench may come back
  ASSERT_TRUE(h.ctl.on_hal_status(h.hal));
  for (int n = 0; n < 3 * Controller::kHoldRejectedStates; ++n) {
    const auto& out = h.bad_step();
    ASSERT_TRUE(out.answer) << "state " << n;
    ASSERT_EQ(out.wrench.force_frd_n[2], 0.0) << "state " << n;
  }
}

// Disarmed, a bad state costs nothing to answer: the zero wrench goes on, whatever the run.
TEST(Failsafe, DisarmedEveryBadStateIsStillAnswered) {
  Harness h;
  h.step();
  for (int n = 0; n < 3 * Controller::kHoldRejectedStates; ++n) {
    const auto& out = h.bad_step();
    ASSERT_TRUE(out.answer) << "state " << n;
    ASSERT_FALSE(out.wrench.armed);
  }
}

// One state stamped far in the future is refused, and the states after it are flown: taken at
// its word, it would make every later state look old, and the controller would hold its last
// wrench for ever.
TEST(Failsafe, OneStateFromTheFarFutureIsRefusedAndTheNextOnesFlown) {
  Harness h;
  h.fly_to_hold();
  const auto before = h.ctl.rejected_inputs();
  msg::VehicleState future = h.state;
  future.hdr.stamp_ns = 1'000'000'000'000'000'000ULL;
  future.hdr.origin_ns = future.hdr.stamp_ns;
  const auto& out = h.ctl.on_state(future, nullptr);
  EXPECT_TRUE(out.wrench.armed);
  EXPECT_EQ(h.ctl.rejected_inputs(), before + 1);
  EXPECT_STREQ(h.ctl.last_rejection(), "stamp jumped too far ahead of the one before");
  h.seconds(1.0);
  EXPECT_EQ(h.ctl.rejected_inputs(), before + 1) << h.ctl.last_rejection();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_LT(h.step().wrench.force_frd_n[2], -10.0) << "still holding the vehicle up";
}

// The ack's reason holds 128 characters: a bad mission in a deep directory still names its field.
TEST(Failsafe, ARefusedMissionNamesItsFieldWhateverItsDirectory) {
  const std::string cause = "speed_max_m_s: must be within";
  // The command's text holds 128 characters too: a path that fits it, and that the reason's
  // cause would not fit beside.
  std::filesystem::path dir = ::testing::TempDir();
  while ((dir / "square_with_negative_speed.yaml").string().size() < 100) dir /= "missions_dir";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "square_with_negative_speed.yaml";
  ASSERT_LE(file.string().size(), 128u);
  ASSERT_GT(file.string().size() + 2 + cause.size(), 128u);
  std::ofstream(file) << "frame: takeoff\nspeed_max_m_s: -1\naccel_max_m_s2: 1\n"
                         "waypoints:\n  - {position_ned_m: [1, 0, -1]}\n";
  Harness h;
  h.fly_to_hold();
  EXPECT_EQ(h.command(msg::CMD_MISSION, 0, file.string()), msg::ACK_REJECTED);
  msg::CommandAck ack{};
  ack.reason.assign(h.why());
  EXPECT_NE(ack.reason.view().find(cause), std::string_view::npos) << ack.reason.view();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
}

// A side input whose sender restarted after a gap (a crash-restarted allocator) comes back far
// ahead of its last stamp: taken at once, since the states are there too. One far ahead of the
// states as well is refused. A new clock that fails its checks does not start the order over.
TEST(Failsafe, ASideInputBackFromAGapIsTakenWhereTheStatesAre) {
  Harness h;
  msg::AllocatorStatus a;
  a.hdr = h.state.hdr;
  ASSERT_TRUE(h.ctl.check_allocator(a));
  h.seconds(3.0);  // the allocator silent while it restarts; the states go on
  a.hdr = h.state.hdr;
  EXPECT_TRUE(h.ctl.check_allocator(a)) << "3 s after its last, where the states are";
  msg::AllocatorStatus ahead = a;
  ahead.hdr.stamp_ns += 5'000'000'000;
  EXPECT_FALSE(h.ctl.check_allocator(ahead)) << "5 s ahead of the states too";

  msg::AllocatorStatus bad_new_clock = a;
  bad_new_clock.hdr.clock_id = 99;
  bad_new_clock.unallocated_force_frd_n[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(h.ctl.check_allocator(bad_new_clock));
  msg::AllocatorStatus late = a;
  late.hdr.stamp_ns -= 500'000'000;
  EXPECT_FALSE(h.ctl.check_allocator(late)) << "the refused new clock restarted nothing";
}

// Armed, a vehicle_state on another clock is a second writer (a second estimator, say), not a
// swapped HAL: refused and counted, not flown unjudged between the first writer's states. Once
// disarmed a new clock is taken, as for a HAL swapped on the ground.
TEST(Failsafe, ArmedAStateOnAnotherClockIsRefused) {
  Harness h;
  h.fly_to_hold();
  const std::uint64_t rejected = h.ctl.rejected_inputs();
  const msg::WrenchSetpoint before = h.step().wrench;
  msg::VehicleState other = h.state;
  other.hdr.clock_id = h.state.hdr.clock_id + 1;
  other.hdr.stamp_ns += 1'000'000;
  other.position_ned_m[0] += 4.0;
  const msg::WrenchSetpoint& w = h.ctl.on_state(other, nullptr).wrench;
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 1);
  EXPECT_TRUE(w.armed);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(w.force_frd_n[a], before.force_frd_n[a]) << a;
  h.step(50);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD) << "the first writer flies on";
  EXPECT_NEAR(h.step().wrench.force_frd_n[0], before.force_frd_n[0], 0.05);

  // A HAL restarted with the motors still armed (hal-px4, PX4 flying on) speaks on its new
  // clock: the states follow it there.
  h.hal.hdr.clock_id = h.state.hdr.clock_id + 1;
  h.hal.hdr.stamp_ns = h.state.hdr.stamp_ns;
  ASSERT_TRUE(h.take_over(h.hal));
  h.state.hdr.clock_id = h.hal.hdr.clock_id;
  const std::uint64_t before_follow = h.ctl.rejected_inputs();
  h.step(10);
  EXPECT_EQ(h.ctl.rejected_inputs(), before_follow);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);

  Harness ground;
  ASSERT_EQ(ground.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  const std::uint64_t refused = ground.ctl.rejected_inputs();
  msg::VehicleState swapped = ground.state;
  swapped.hdr.clock_id = 99;
  swapped.hdr.stamp_ns = 5'000'000;
  ground.ctl.on_state(swapped, nullptr);
  EXPECT_EQ(ground.ctl.rejected_inputs(), refused) << "disarmed, a new HAL's clock starts over";
}

// A second estimator started beside the flying one answers the same imu, uninitialised at first:
// flown between the followed one's states, they had the controller land the vehicle.
msg::VehicleState second_estimators(const msg::VehicleState& followed) {
  msg::VehicleState s = followed;
  s.source_id = 99;
  s.status = msg::ESTIMATE_UNINITIALISED;
  for (double& p : s.position_ned_m) p = 0.0;
  return s;
}

TEST(Failsafe, ASecondEstimatorsStatesAreRefusedAndTheFollowedOneFlown) {
  Harness h;
  h.fly_to_hold();
  const std::uint64_t rejected = h.ctl.rejected_inputs();
  for (int n = 0; n < 2000; ++n) {
    const bool other_first = n % 2 == 0;
    if (other_first) {
      // The same stamp as the followed state that comes next.
      msg::VehicleState other = second_estimators(h.state);
      other.hdr.stamp_ns += 1'000'000;
      other.hdr.origin_ns = other.hdr.stamp_ns;
      const auto& out = h.feed(other);
      ASSERT_TRUE(out.other_source) << n;
      ASSERT_FALSE(out.answer) << "in real time the followed estimator's state is answered";
    }
    const auto& mine = h.step();
    ASSERT_FALSE(mine.other_source) << n;
    ASSERT_TRUE(mine.answer);
    ASSERT_TRUE(mine.wrench.armed);
    if (!other_first) {
      const auto& out = h.feed(second_estimators(h.state));
      ASSERT_TRUE(out.other_source) << "after the followed one's, with its stamp: " << n;
    }
  }
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_NONE);
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 2000);
  EXPECT_STREQ(h.ctl.last_rejection(),
               "from a second estimator on the domain (another source_id): not followed");
}

// In lockstep only once the followed estimator has missed a step: answered before, the other's
// state could be first at the allocator, and which one was would be timing, not the seed.
TEST(Failsafe, InLockstepASecondEstimatorsStateIsAnsweredOnlyOnceTheFollowedOneMissedAStep) {
  Harness h({}, 0, /*lockstep=*/true);
  h.fly_to_hold();
  const msg::WrenchSetpoint last = h.step().wrench;
  msg::VehicleState other = second_estimators(h.state);
  EXPECT_FALSE(h.feed(other).answer) << "beside a followed state of the same step";
  other.hdr.stamp_ns += 1'000'000;
  other.hdr.origin_ns = other.hdr.stamp_ns;
  ++other.hdr.seq;
  EXPECT_FALSE(h.feed(other).answer) << "the next step's: the followed one may still come";
  EXPECT_FALSE(h.feed(other).answer) << "said again, within the HAL's step timeout";
  other.hdr.stamp_ns += 1'000'000;  // the HAL gave that step up and went on
  other.hdr.origin_ns = other.hdr.stamp_ns;
  ++other.hdr.seq;
  const auto& again = h.feed(other);
  EXPECT_TRUE(again.other_source);
  ASSERT_TRUE(again.answer) << "a lockstep HAL waits for an answer to every step";
  EXPECT_TRUE(again.wrench.armed) << "the last wrench, held as for a rejected state";
  EXPECT_EQ(again.wrench.force_frd_n[2], last.force_frd_n[2]);
  EXPECT_EQ(again.wrench.hdr.seq, last.hdr.seq + 1);
  EXPECT_EQ(again.wrench.hdr.origin_ns, other.hdr.origin_ns);
  EXPECT_EQ(h.step().wrench.hdr.seq, last.hdr.seq + 2) << "and the followed one goes on";
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
}

// A restarted estimator, the old one silent: followed once its run is 20 states and 250 ms wide.
TEST(Failsafe, AnEstimatorThatTookOverFromASilentOneIsFollowed) {
  Harness h;
  h.step(10);
  h.state.source_id = 5;
  int refused = 0;
  while (h.step().other_source) ASSERT_LT(++refused, 1000);
  EXPECT_EQ(refused, 250) << "taken at the state 250 ms after the run's first";
  EXPECT_FALSE(h.step().other_source);
  h.state.source_id = 0;
  EXPECT_TRUE(h.step().other_source) << "the first one, speaking again, is now the second";
}

// hal-px4 in lockstep says its first status before PX4's first sample, stamped 0 ("no stamp"):
// that is not the stream's last, so the first real stamp, seconds later, is no jump.
TEST(Failsafe, AHalStatusWithoutAStampIsNotTheStreamsLast) {
  Harness h;  // whose first status, from a HAL that has just started, is stamped 0
  ASSERT_EQ(h.hal.hdr.stamp_ns, 0u);
  msg::HalStatus hal = h.hal;
  hal.hdr.stamp_ns = 5'000'000'000;  // ahead of every state on its clock
  EXPECT_TRUE(h.ctl.on_hal_status(hal));
  hal.hdr.stamp_ns = 0;
  EXPECT_FALSE(h.ctl.on_hal_status(hal)) << "once stamped, 0 is a step back";
}

TEST(Failsafe, BadSideInputsAreRejected) {
  Harness h;
  msg::TrajectorySetpoint sp;
  sp.position_valid = true;
  sp.position_ned_m[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(h.ctl.on_trajectory_setpoint(sp));
  sp.position_ned_m[0] = 1e9;
  EXPECT_FALSE(h.ctl.on_trajectory_setpoint(sp));
  sp.position_ned_m[0] = 50.0;  // finite, but outside the geofence
  EXPECT_FALSE(h.ctl.on_trajectory_setpoint(sp));
  msg::HalStatus hal = h.hal;
  hal.battery_remaining = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(h.ctl.on_hal_status(hal));
  msg::AllocatorStatus a;
  a.unallocated_force_frd_n[1] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(h.ctl.check_allocator(a));
  EXPECT_EQ(h.ctl.rejected_inputs(), 5u);
  // An allocator_status older than the last one taken is refused; the same one again is not.
  a.unallocated_force_frd_n[1] = 0.0;
  a.hdr = {2'000'000, 2'000'000, 2, 1};
  EXPECT_TRUE(h.ctl.check_allocator(a));
  EXPECT_TRUE(h.ctl.check_allocator(a));
  msg::AllocatorStatus late = a;
  late.hdr.stamp_ns = 1'000'000;
  EXPECT_FALSE(h.ctl.check_allocator(late));
  EXPECT_EQ(h.ctl.rejected_inputs(), 6u);
  late.hdr.clock_id = 2;  // a new clock (a swapped HAL) starts over
  EXPECT_TRUE(h.ctl.check_allocator(late));
  msg::Command arm;
  arm.kind = msg::CMD_TAKEOFF;
  arm.param[0] = std::numeric_limits<double>::quiet_NaN();
  const char* why = nullptr;
  EXPECT_EQ(h.ctl.judge(arm, why), msg::ACK_REJECTED);
  EXPECT_STREQ(why, "a parameter is not finite");
}

TEST(Failsafe, RuntimeParametersAreValidated) {
  Harness h;
  EXPECT_EQ(h.command(msg::CMD_SET_PARAM, 1.2, "velocity.xy_p"), msg::ACK_ACCEPTED) << h.why();
  EXPECT_DOUBLE_EQ(h.ctl.config().vel_xy_p, 1.2);
  EXPECT_EQ(h.command(msg::CMD_SET_PARAM, 30.0, "acceleration.tilt_max_deg"), msg::ACK_ACCEPTED);
  EXPECT_NEAR(h.ctl.config().tilt_max_rad, 30.0 * M_PI / 180.0, 1e-12);
  // Each refused value is a bad input, counted as any other.
  const std::uint64_t rejected = h.ctl.rejected_inputs();
  EXPECT_EQ(h.command(msg::CMD_SET_PARAM, -1.0, "velocity.xy_p"), msg::ACK_REJECTED);
  EXPECT_NE(h.why().find("velocity.xy_p: must be within"), std::string::npos) << h.why();
  EXPECT_EQ(h.command(msg::CMD_SET_PARAM, 1.0, "velocity.xyp"), msg::ACK_REJECTED);
  EXPECT_EQ(h.why(), "velocity.xyp: unknown parameter");
  EXPECT_EQ(h.command(msg::CMD_SET_MODE, 3.0), msg::ACK_REJECTED);
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 3);
  EXPECT_DOUBLE_EQ(h.ctl.config().vel_xy_p, 1.2) << "a rejected value changes nothing";
  EXPECT_EQ(h.command(msg::CMD_SET_PARAM, 1.0, "control_mode"), msg::ACK_ACCEPTED);
  EXPECT_EQ(h.ctl.control_mode(), msg::CONTROL_MODE_CONVENTIONAL);
}

}  // namespace
}  // namespace omni::controller::test
