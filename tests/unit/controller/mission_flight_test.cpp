// The whole controller flying the square mission on lib/model's simulator
// (actuator lag, servo rate, ground contact) with an ideal allocator written
// here: u = B^+ v, the least-squares split of the wrench over the rotors.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>

#include "harness.hpp"
#include "omni/model/effectiveness_matrix.hpp"
#include "omni/model/rotor_force_split.hpp"
#include "omni/model/simulator_core.hpp"

namespace omni::controller::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Flight {
  double max_tilt_in_mission_rad = 0.0;
  double max_tracking_error_m = 0.0;
  std::vector<std::uint8_t> modes;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
  bool completed = false;
};

Flight fly_square(std::uint8_t control_mode) {
  const auto vehicle = x500();
  model::SimulatorOptions so;
  so.com_offset = false;
  so.tilt_thrust_loss = false;
  model::SimulatorCore sim(vehicle, so);
  ControllerConfig config = x500_config();
  config.control_mode = control_mode;
  Controller ctl(vehicle, config, msg::schema_hash());
  const Eigen::MatrixXd pinv =
      model::effectiveness_matrix(vehicle).completeOrthogonalDecomposition().pseudoInverse();
  auto cmd = sim.make_command();
  Eigen::VectorXd u(2 * sim.rotor_count());

  msg::HalStatus hal;
  hal.ready = hal.link_ok = true;
  hal.battery_remaining = -1.0;
  Flight f;
  std::uint64_t id = 0;
  auto command = [&](std::uint8_t kind, double p0, const std::string& text) {
    msg::Command c;
    c.kind = kind;
    c.command_id = ++id;
    c.param[0] = p0;
    c.text.assign(text);
    const char* why = nullptr;
    const auto r = ctl.judge(c, why);
    EXPECT_EQ(r, msg::ACK_ACCEPTED) << why;
  };
  const std::uint64_t dt_ns = 1'000'000;
  for (std::uint64_t k = 1; k <= 60'000; ++k) {
    const auto& x = sim.state();
    msg::VehicleState s;
    s.hdr = {k * dt_ns, k * dt_ns, k, 3};
    s.status = msg::ESTIMATE_OK;
    for (int i = 0; i < 3; ++i) {
      s.position_ned_m[i] = x.position_ned_m[i];
      s.velocity_ned_m_s[i] = x.velocity_ned_m_s[i];
      s.angular_velocity_frd_rad_s[i] = x.angular_velocity_frd_rad_s[i];
    }
    s.attitude_wxyz = {x.attitude.w(), x.attitude.x(), x.attitude.y(), x.attitude.z()};
    if (k % 100 == 1) {
      hal.on_ground = sim.ground().on_ground;
      ctl.on_hal_status(hal);
    }
    const auto& out = ctl.on_state(s, nullptr);
    if (f.modes.empty() || f.modes.back() != ctl.flight_mode())
      f.modes.push_back(ctl.flight_mode());

    if (k == 500) {
      command(msg::CMD_ARM, 0, "");
      hal.armed = true;  // the HAL arms too, and says so in its next status
    }
    if (k == 1000) command(msg::CMD_TAKEOFF, 1.5, "");
    if (ctl.flight_mode() == msg::FLIGHT_HOLD && !f.completed && id == 2)
      command(msg::CMD_MISSION, 0, mission_path("square.yaml"));
    if (ctl.flight_mode() == msg::FLIGHT_HOLD && ctl.publish_status().mission_complete &&
        !f.completed) {
      f.completed = true;
      command(msg::CMD_LAND, 0, "");
    }
    if (ctl.flight_mode() == msg::FLIGHT_MISSION) {
      f.max_tilt_in_mission_rad = std::max(f.max_tilt_in_mission_rad, tilt_of(x.attitude));
      f.max_tracking_error_m = std::max(f.max_tracking_error_m,
                                        (ctl.reference().position_ned_m - x.position_ned_m).norm());
    }
    if (ctl.flight_mode() == msg::FLIGHT_DISARMED && f.completed) break;

    model::WrenchVector v;
    v << Eigen::Vector3d::Map(out.wrench.torque_frd_nm.data()),
        Eigen::Vector3d::Map(out.wrench.force_frd_n.data());
    u = pinv * v;
    model::rotors_from_u(u, cmd.thrust_n, cmd.tilt_rad);
    cmd.armed = out.wrench.armed;
    sim.step(cmd);
  }
  f.final_position = sim.state().position_ned_m;
  ::testing::Test::RecordProperty("max_tilt_deg", std::to_string(f.max_tilt_in_mission_rad / kDeg));
  ::testing::Test::RecordProperty("max_tracking_error_m", std::to_string(f.max_tracking_error_m));
  return f;
}

TEST(MissionFlight, OmniFliesTheSquareLevelAndLandsWhereItStarted) {
  const Flight f = fly_square(msg::CONTROL_MODE_OMNI);
  EXPECT_TRUE(f.completed);
  const std::vector<std::uint8_t> expected = {
      msg::FLIGHT_DISARMED, msg::FLIGHT_ARMED_IDLE, msg::FLIGHT_TAKEOFF, msg::FLIGHT_HOLD,
      msg::FLIGHT_MISSION,  msg::FLIGHT_HOLD,       msg::FLIGHT_LAND,    msg::FLIGHT_DISARMED};
  EXPECT_EQ(f.modes, expected);
  EXPECT_LT(f.max_tilt_in_mission_rad, 0.5 * kDeg);
  EXPECT_LT(f.max_tracking_error_m, 0.1);
  EXPECT_LT(f.final_position.head<2>().norm(), 0.05);
  EXPECT_NEAR(f.final_position.z(), 0.0, 0.02) << "on the ground";
}

TEST(MissionFlight, ConventionalTiltsOnTheSquare) {
  const Flight f = fly_square(msg::CONTROL_MODE_CONVENTIONAL);
  EXPECT_TRUE(f.completed);
  // The paper: about 11 degrees at 2 m/s^2 (atan(2 / 9.81) = 11.5).
  EXPECT_GT(f.max_tilt_in_mission_rad, 9.0 * kDeg);
  EXPECT_LT(f.max_tilt_in_mission_rad, 16.0 * kDeg);
  // It lags while it rotates into each acceleration: more error than omni.
  EXPECT_LT(f.max_tracking_error_m, 0.25);
}

}  // namespace
}  // namespace omni::controller::test
