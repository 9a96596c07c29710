// Trajectories respect their limits and end on the waypoint; mission and
// controller files are validated with messages naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "closed_loop.hpp"
#include "harness.hpp"
#include "omni/controller/mission.hpp"
#include "omni/msg/trajectory_setpoint.hpp"

namespace omni::controller::test {
namespace {

struct Peaks {
  double speed = 0.0, accel = 0.0, yaw_rate = 0.0, jerk = 0.0, yaw_accel = 0.0;
};

Peaks scan(const JerkLimitedSegment& seg) {
  Peaks p;
  Reference r;
  Eigen::Vector3d last_accel = Eigen::Vector3d::Zero();
  double last_yaw_rate = 0.0;
  const double dt = seg.duration_s() / 20000.0;
  for (int i = 0; i <= 20000; ++i) {
    seg.sample(dt * i, r);
    if (i > 0) p.jerk = std::max(p.jerk, (r.acceleration_ned_m_s2 - last_accel).norm() / dt);
    if (i > 0) p.yaw_accel = std::max(p.yaw_accel, std::abs(r.yaw_rate_rad_s - last_yaw_rate) / dt);
    last_accel = r.acceleration_ned_m_s2;
    last_yaw_rate = r.yaw_rate_rad_s;
    p.speed = std::max(p.speed, r.velocity_ned_m_s.norm());
    p.accel = std::max(p.accel, r.acceleration_ned_m_s2.norm());
    p.yaw_rate = std::max(p.yaw_rate, std::abs(r.yaw_rate_rad_s));
  }
  return p;
}

TEST(Trajectory, SegmentsRespectTheirLimitsAndEndAtRestOnTheWaypoint) {
  const Eigen::Vector3d a(0.0, 0.0, -1.5);
  for (const auto& [to, lim] :
       {std::pair{Eigen::Vector3d(2.0, 0.0, -1.5), SegmentLimits{1.0, 2.0, 1.0}},
        std::pair{Eigen::Vector3d(0.3, 0.1, -1.5), SegmentLimits{1.0, 2.0, 1.0}},
        std::pair{Eigen::Vector3d(8.0, -3.0, -4.0), SegmentLimits{2.0, 0.5, 1.0}}}) {
    const JerkLimitedSegment seg(a, 0.0, to, 0.5, lim);
    const Peaks p = scan(seg);
    EXPECT_LE(p.speed, lim.speed_max_m_s * (1.0 + 1e-9));
    EXPECT_LE(p.accel, lim.accel_max_m_s2 * (1.0 + 1e-9));
    EXPECT_LE(p.yaw_rate, lim.yaw_rate_max_rad_s * (1.0 + 1e-9));
    EXPECT_LE(p.jerk, lim.jerk_max_m_s3 * (1.0 + 1e-6));
    EXPECT_LE(p.yaw_accel, lim.yaw_accel_max_rad_s2 * (1.0 + 1e-6));
    // At least one limit is reached: the segment is not slower than needed.
    EXPECT_GT(std::max({p.speed / lim.speed_max_m_s, p.accel / lim.accel_max_m_s2,
                        p.yaw_rate / lim.yaw_rate_max_rad_s, p.jerk / lim.jerk_max_m_s3,
                        p.yaw_accel / lim.yaw_accel_max_rad_s2}),
              0.99);
    Reference end;
    seg.sample(seg.duration_s() + 1.0, end);
    EXPECT_EQ(end.position_ned_m, to);
    EXPECT_EQ(end.velocity_ned_m_s.norm(), 0.0);
    EXPECT_EQ(end.acceleration_ned_m_s2.norm(), 0.0);
    EXPECT_DOUBLE_EQ(end.yaw_rad, 0.5);
  }
}

TEST(Trajectory, TheSquaresLegReachesItsAccelerationLimit) {
  // Long enough for the paper's 2 m/s^2 and 1 m/s: what makes the
  // conventional vehicle tilt by about 11 degrees.
  const JerkLimitedSegment seg({0, 0, -1.5}, 0.0, {2, 0, -1.5}, 0.0, {1.0, 2.0, 1.0});
  const Peaks p = scan(seg);
  EXPECT_NEAR(p.speed, 1.0, 1e-9);
  EXPECT_NEAR(p.accel, 2.0, 1e-9);
}

TEST(Trajectory, YawTakesTheShortWayRound) {
  const JerkLimitedSegment seg({0, 0, 0}, 3.0, {0, 0, 0}, -3.0, {1.0, 1.0, 1.0});
  Reference mid;
  seg.sample(seg.duration_s() / 2.0, mid);
  EXPECT_GT(std::abs(mid.yaw_rad), 3.0) << "through pi, not through zero";
  EXPECT_LT(seg.duration_s(), 2.0);
}

TEST(Mission, SquareFileIsThePapersExperiment) {
  const Mission m = load_mission_file(mission_path("square.yaml"));
  EXPECT_TRUE(m.relative_to_takeoff);
  EXPECT_LE(m.limits.speed_max_m_s, 1.0);
  EXPECT_LE(m.limits.accel_max_m_s2, 2.0);
  ASSERT_EQ(m.waypoints.size(), 4u);
  for (const auto& w : m.waypoints) {
    EXPECT_EQ(w.attitude_mode, msg::ATTITUDE_LEVEL);
    EXPECT_DOUBLE_EQ(w.position_ned_m.z(), -1.5);
    EXPECT_GT(w.hold_s, 0.0) << "stops at each corner";
  }
  for (std::size_t i = 0; i < 4; ++i) {
    const auto d = m.waypoints[(i + 1) % 4].position_ned_m - m.waypoints[i].position_ned_m;
    EXPECT_NEAR(d.norm(), 2.0, 1e-12);
  }
  // Its acceleration fits the omni mode's level envelope.
  const auto limits = derive_limits(x500());
  EXPECT_LE(m.limits.accel_max_m_s2,
            std::min(x500_config().omni_accel_xy_max_m_s2, limits.level_lateral_accel_m_s2));
}

TEST(Mission, TrackVisitsEachWaypointAndCompletes) {
  const Mission m = load_mission_file(mission_path("square.yaml"));
  const Eigen::Vector3d takeoff(1.0, 1.0, 0.0);
  const MissionTrack track(m, takeoff + Eigen::Vector3d(0, 0, -1.5), 0.0, takeoff);
  int last = -1;
  Reference r;
  for (double t = 0.0; t < track.duration_s(); t += 0.01) {
    const auto s = track.sample(t, r);
    EXPECT_GE(s.waypoint_index, last);
    if (s.waypoint_index != last && last >= 0) {
      EXPECT_NEAR((r.position_ned_m - track.target(last)).norm(), 0.0, 1e-3);
    }
    last = s.waypoint_index;
    EXPECT_LE(r.velocity_ned_m_s.norm(), 1.0 + 1e-9);
    EXPECT_LE(r.acceleration_ned_m_s2.norm(), 2.0 + 1e-9);
    EXPECT_FALSE(s.complete);
  }
  const auto end = track.sample(track.duration_s(), r);
  EXPECT_TRUE(end.complete);
  EXPECT_EQ(end.waypoint_index, 3);
  EXPECT_EQ(r.position_ned_m, takeoff + Eigen::Vector3d(0, 0, -1.5));
}

void expect_mission_error(const std::string& yaml, const std::string& needle) {
  try {
    parse_mission_yaml(yaml, "m.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const MissionError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Mission, BadFilesAreRejectedNamingTheField) {
  const std::string head = "frame: takeoff\nspeed_max_m_s: 1\naccel_max_m_s2: 1\n";
  expect_mission_error(head, "waypoints: required");
  expect_mission_error(head + "waypoints:\n  - {position_ned_m: [.nan, 0, -1]}\n",
                       "waypoints[0].position_ned_m: must be finite");
  expect_mission_error(head + "waypoints:\n  - {position_ned_m: [1e9, 0, -1]}\n",
                       "waypoints[0].position_ned_m: must be within");
  expect_mission_error(head + "waypoints:\n  - {position_ned_m: [1, 0]}\n",
                       "waypoints[0].position_ned_m: expected [x, y, z]");
  expect_mission_error(head + "waypoints:\n  - {position_ned_m: [1, 0, -1], hold: 2}\n",
                       "waypoints[0].hold: unknown key");
  expect_mission_error(head + "waypoints:\n  - {position_ned_m: [1, 0, -1], attitude: fixed}\n",
                       "waypoints[0].attitude_rp_deg");
  expect_mission_error(head + "waypoints:\n  - {position_ned_m: [1, 0, -1], attitude: sideways}\n",
                       "waypoints[0].attitude: expected level, fixed or min_tilt");
  expect_mission_error("frame: takeoff\nspeed_max_m_s: inf\naccel_max_m_s2: 1\nwaypoints: []\n",
                       "speed_max_m_s");
  expect_mission_error("frame: nowhere\nspeed_max_m_s: 1\naccel_max_m_s2: 1\n", "frame: expected");
  // YAML says a quoted number is text.
  expect_mission_error(head + "waypoints:\n  - {position_ned_m: [1, \"0\", -1]}\n",
                       "waypoints[0].position_ned_m: expected a number");
  expect_mission_error(
      "frame: takeoff\nspeed_max_m_s: '1'\naccel_max_m_s2: 1\nwaypoints:\n"
      "  - {position_ned_m: [1, 0, -1]}\n",
      "speed_max_m_s: expected a number");
  expect_mission_error("{{{", "not valid YAML");
  // A list or a map where a word goes names the field, not only yaml-cpp's line and column.
  const std::string limits = "speed_max_m_s: 1\naccel_max_m_s2: 1\n";
  const std::string wp = "waypoints:\n  - {position_ned_m: [1, 0, -1]}\n";
  expect_mission_error("frame: [takeoff]\n" + limits + wp, "frame: expected a word");
  expect_mission_error("name: [a, b]\nframe: takeoff\n" + limits + wp, "name: expected a word");
  expect_mission_error("attitude: [level]\nframe: takeoff\n" + limits + wp,
                       "attitude: expected a word");
  expect_mission_error("[a]: 1\nframe: takeoff\n" + limits + wp, "a key that is not a word");
  expect_mission_error("frame: takeoff\nframe: absolute\n" + limits + wp, "frame: duplicate key");
  expect_mission_error("frame: takeoff\n" + limits +
                           "waypoints:\n  - {position_ned_m: [1, 0, -1], hold_s: 1, hold_s: 2}\n",
                       "waypoints[0].hold_s: duplicate key");
  EXPECT_THROW(load_mission_file("/nonexistent/mission.yaml"), MissionError);
}

TEST(Mission, FixedAttitudeWaypointsCarryTheirAttitude) {
  const Mission m = parse_mission_yaml(
      "frame: absolute\nspeed_max_m_s: 1\naccel_max_m_s2: 1\nwaypoints:\n"
      "  - {position_ned_m: [1, 0, -1], yaw_deg: 90, attitude: fixed, attitude_rp_deg: [10, 0]}\n",
      "m.yaml");
  ASSERT_EQ(m.waypoints.size(), 1u);
  const auto& q = m.waypoints[0].attitude;
  EXPECT_NEAR(tilt_of(q), 10.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(yaw_of(q), M_PI / 2.0, 1e-9);
  EXPECT_FALSE(m.relative_to_takeoff);
}

// A mission's geofence is its flight's: once landed and disarmed, the next flight is fenced by
// the vehicle file again, not by the last mission (its take-off was refused as outside).
TEST(Mission, AMissionsGeofenceEndsWithItsFlight) {
  Harness h;
  h.fly_to_hold();
  const std::string path = ::testing::TempDir() + "/small-fence.yaml";
  std::ofstream(path) << "frame: takeoff\nspeed_max_m_s: 1\naccel_max_m_s2: 1\n"
                         "geofence: {min_ned_m: [-1, -1, -3], max_ned_m: [1, 1, 0.5]}\n"
                         "waypoints:\n  - {position_ned_m: [0.5, 0, -1.5]}\n";
  ASSERT_EQ(h.command(msg::CMD_MISSION, 0, path), msg::ACK_ACCEPTED) << h.why();
  h.seconds(0.5);
  ASSERT_EQ(h.command(msg::CMD_LAND), msg::ACK_ACCEPTED) << h.why();
  h.hal.on_ground = true;
  h.ctl.on_hal_status(h.hal);
  h.seconds(1.0);
  ASSERT_EQ(h.ctl.flight_mode(), msg::FLIGHT_DISARMED);
  h.hal.armed = false;
  h.ctl.on_hal_status(h.hal);
  h.state.position_ned_m[0] = 3.0;  // inside the vehicle's 5 m, outside the mission's 1 m
  h.set_z(0.0);
  h.seconds(0.2);
  ASSERT_EQ(h.command(msg::CMD_ARM), msg::ACK_ACCEPTED) << h.why();
  EXPECT_EQ(h.command(msg::CMD_TAKEOFF, 1.5), msg::ACK_ACCEPTED) << h.why();
}

// A fence that leaves out where the vehicle is would be breached at once: the mission would be
// acknowledged and the failsafe's landing flown instead.
TEST(Mission, AMissionWhoseGeofenceLeavesTheVehicleOutIsRefused) {
  Harness h;
  h.fly_to_hold();
  const std::string path = ::testing::TempDir() + "/fence-elsewhere.yaml";
  std::ofstream(path) << "frame: takeoff\nspeed_max_m_s: 1\naccel_max_m_s2: 1\n"
                         "geofence: {min_ned_m: [1, -5, -3], max_ned_m: [5, 5, 0.5]}\n"
                         "waypoints:\n  - {position_ned_m: [2, 0, -1.5]}\n";
  EXPECT_EQ(h.command(msg::CMD_MISSION, 0, path), msg::ACK_REJECTED);
  EXPECT_NE(h.why().find("outside the mission's geofence"), std::string::npos) << h.why();
  h.step();
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  EXPECT_EQ(h.ctl.failsafe(), msg::CONTROLLER_FAILSAFE_NONE);
}

TEST(Mission, AMissionOutsideTheGeofenceIsRefusedAndTheHoldKept) {
  Harness h;
  h.fly_to_hold();
  const std::string path = ::testing::TempDir() + "/far.yaml";
  std::ofstream(path) << "frame: takeoff\nspeed_max_m_s: 1\naccel_max_m_s2: 1\nwaypoints:\n"
                         "  - {position_ned_m: [20, 0, -1.5]}\n";
  const auto rejected = h.ctl.rejected_inputs();
  EXPECT_EQ(h.command(msg::CMD_MISSION, 0, path), msg::ACK_REJECTED);
  EXPECT_NE(h.why().find("waypoint 0 is outside the geofence"), std::string::npos) << h.why();
  EXPECT_EQ(h.command(msg::CMD_MISSION, 0, "/nonexistent.yaml"), msg::ACK_REJECTED);
  EXPECT_NE(h.why().find("cannot open"), std::string::npos);
  EXPECT_EQ(h.ctl.flight_mode(), msg::FLIGHT_HOLD);
  // Both are bad requests, counted and logged like any refused input.
  EXPECT_EQ(h.ctl.rejected_inputs(), rejected + 2);
  EXPECT_NE(std::string(h.ctl.last_rejection()).find("cannot open"), std::string::npos);
}

void expect_config_error(const std::string& yaml, const std::string& needle) {
  try {
    parse_controller_config(yaml, "c.yaml");
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ControllerFile, DeployedFilesLoadAndBadOnesNameTheKey) {
  const ControllerConfig c = x500_config();
  EXPECT_EQ(c.control_mode, msg::CONTROL_MODE_OMNI);
  EXPECT_DOUBLE_EQ(c.pos_xy_p, 0.95);
  EXPECT_DOUBLE_EQ(c.rate_roll.d, 0.003);
  EXPECT_NEAR(c.tilt_max_rad, M_PI / 4.0, 1e-12);
  EXPECT_NO_THROW(load_controller_config(std::string(OMNI_SOURCE_DIR) +
                                         "/deploy/controllers/hexa-gimbal.yaml"));
  expect_config_error("", "c.yaml: is empty (no settings): write {} to take every default");
  expect_config_error("# velocity: {xy_p: 2}\n", "c.yaml: is empty");
  EXPECT_NO_THROW(parse_controller_config("{}", "c.yaml"));
  expect_config_error("velocity: {xy_p: .nan}", "velocity.xy_p: value is not finite");
  expect_config_error("velocity: {xy_p: -2}", "velocity.xy_p: must be within");
  expect_config_error("velocity: {xy_q: 1}", "velocity.xy_q: unknown parameter");
  expect_config_error("rate: {roll: {p: fast}}", "rate.roll.p: expected a number");
  expect_config_error("rate: {roll: {p: \"0.15\"}}",
                      "rate.roll.p: expected a number, got the string \"0.15\"");
  expect_config_error("control_mode: sideways", "control_mode: expected omni or conventional");
  expect_config_error("failsafe: {degraded_hold_after_s: 3, degraded_land_after_s: 1}",
                      "degraded_land_after_s");
  // A relation holds of the file, whatever order its keys come in (hold 10 s is past the
  // default land time of 5 s until the land key is read).
  for (const char* yaml : {"failsafe: {degraded_hold_after_s: 10, degraded_land_after_s: 20}",
                           "failsafe: {degraded_land_after_s: 20, degraded_hold_after_s: 10}"}) {
    ControllerConfig both;
    EXPECT_NO_THROW(both = parse_controller_config(yaml, "c.yaml")) << yaml;
    EXPECT_DOUBLE_EQ(both.degraded_hold_after_s, 10.0) << yaml;
    EXPECT_DOUBLE_EQ(both.degraded_land_after_s, 20.0) << yaml;
  }
  expect_config_error("failsafe: {degraded_land_after_s: 1, degraded_hold_after_s: 3}",
                      "c.yaml: failsafe.degraded_land_after_s: must not be less than");
  expect_config_error("velocity: {xy_p: 1, xy_p: 2}", "c.yaml: velocity.xy_p: duplicate key");
  expect_config_error("flight: {takeoff_height_m: 3}\nfailsafe: {max_altitude_m: 2}",
                      "c.yaml: flight.takeoff_height_m: must not be above failsafe.max_altitude_m");
  EXPECT_THROW(load_controller_config("/nonexistent.yaml"), ConfigError);
}

TEST(VehicleLimits, ComeFromTheVehicleFile) {
  const auto v = x500();
  const auto l = derive_limits(v);
  EXPECT_NEAR(l.hover_thrust_n, v.mass_kg * 9.80665, 1e-12);
  // DESIGN.md §7: about 0.25 m * sqrt(2)/2 * 26 N on roll.
  EXPECT_NEAR(l.torque_authority_nm.x(), 0.25 * std::sqrt(0.5) * 26.0, 0.01);
  EXPECT_NEAR(l.torque_authority_nm.y(), l.torque_authority_nm.x(), 1e-9);
  EXPECT_NEAR(l.torque_authority_nm.z(), 4 * 0.016 * 6.5, 1e-6);
  // Even vertical spread, tilt 40 deg, weakest direction (a diagonal):
  // 2 rotors' tangents along it, m g / 4 tan 40 each.
  EXPECT_NEAR(l.level_lateral_accel_m_s2, 9.80665 / 2.0 * std::tan(40.0 * M_PI / 180.0), 1e-6);
  EXPECT_DOUBLE_EQ(l.collective_max_n, 4 * 13.0);
}

}  // namespace
}  // namespace omni::controller::test
