// Ground contact through the simulator core: resting, dropping, landing tilted and sliding,
// lift-off and landing under power.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "omni/model/physical_constants.hpp"
#include "omni/model/simulator_core.hpp"
#include "physics_test_support.hpp"

namespace omni::model {
namespace {

using testing::at;
using testing::hexa;
using testing::x500;

double tilt_from_level_rad(const Eigen::Quaterniond& attitude) {
  const Eigen::Vector3d down_body_in_world = attitude * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(down_body_in_world.z(), -1.0, 1.0));
}

TEST(GroundContact, ResumesRestingAtIdleWithoutSinkingOrDrifting) {
  for (const VehicleSpec* vehicle : {&x500(), &hexa()}) {
    SimulatorCore sim(*vehicle);
    sim.reset(at({1.0, -2.0, 0.0}));
    ASSERT_TRUE(sim.ground().on_ground);
    ActuatorCommand command = sim.make_command();
    command.armed = true;
    command.thrust_n.setConstant(0.0);  // clamped to idle
    for (int k = 0; k < 5000; ++k) {
      sim.step(command);
      ASSERT_EQ(sim.state().position_ned_m, Eigen::Vector3d(1.0, -2.0, 0.0));
    }
    EXPECT_NEAR(sim.actuators().thrust_n.minCoeff(), vehicle->rotors[0].thrust_min_n, 1e-9);
    EXPECT_TRUE(sim.ground().on_ground);
    EXPECT_EQ(sim.ground().touchdown_count, 0);
    EXPECT_EQ(sim.state().velocity_ned_m_s, Eigen::Vector3d::Zero());
    EXPECT_LT(tilt_from_level_rad(sim.state().attitude), 1e-12);
    EXPECT_EQ(sim.acceleration_ned_m_s2(), Eigen::Vector3d::Zero());
  }
}

TEST(GroundContact, ADropFromOneMetreLandsWithoutPenetrationOrBounce) {
  SimulatorCore sim(x500());
  sim.reset(at({0.0, 0.0, -1.0}));
  ASSERT_FALSE(sim.ground().on_ground);
  const ActuatorCommand off = sim.make_command();
  double deepest_z = -1.0;
  double highest_after_touchdown_z = 0.0;
  for (int k = 0; k < 3000; ++k) {
    sim.step(off);
    deepest_z = std::max(deepest_z, sim.state().position_ned_m.z());
    if (sim.ground().touchdown_count > 0) {
      highest_after_touchdown_z =
          std::min(highest_after_touchdown_z, sim.state().position_ned_m.z());
    }
  }
  const double free_fall_speed = std::sqrt(2.0 * kStandardGravity_m_s2 * 1.0);  // 4.43 m/s
  EXPECT_LE(deepest_z, 0.0);
  EXPECT_GE(highest_after_touchdown_z, -1e-3);
  EXPECT_TRUE(sim.ground().on_ground);
  EXPECT_EQ(sim.ground().touchdown_count, 1);
  EXPECT_GE(sim.ground().last_touchdown_speed_m_s, free_fall_speed);
  EXPECT_LT(sim.ground().last_touchdown_speed_m_s,
            free_fall_speed + kStandardGravity_m_s2 * sim.dt_s());
  EXPECT_EQ(sim.state().velocity_ned_m_s, Eigen::Vector3d::Zero());
  RecordProperty("touchdown_speed_m_s", testing::figure(sim.ground().last_touchdown_speed_m_s));
}

TEST(GroundContact, ATiltedSlidingLandingStopsAndLevelsWithHeadingKept) {
  SimulatorCore sim(x500());
  RigidBodyState start = at({0.0, 0.0, -0.2});
  const double yaw = 0.7;
  start.attitude = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitY());
  start.velocity_ned_m_s = Eigen::Vector3d(1.0, -0.5, 0.5);
  start.angular_velocity_frd_rad_s = Eigen::Vector3d(0.3, -0.2, 0.5);
  sim.reset(start);
  const ActuatorCommand off = sim.make_command();
  while (sim.ground().touchdown_count == 0) sim.step(off);
  const Eigen::Vector3d touchdown_position = sim.state().position_ned_m;
  for (int k = 0; k < 1000; ++k) sim.step(off);
  EXPECT_EQ(sim.state().position_ned_m, touchdown_position);  // friction: no sliding
  EXPECT_EQ(sim.state().angular_velocity_frd_rad_s, Eigen::Vector3d::Zero());
  EXPECT_LT(tilt_from_level_rad(sim.state().attitude), 1e-6);  // 1 s = 20 leveling constants
  const Eigen::Vector3d forward = sim.state().attitude * Eigen::Vector3d::UnitX();
  const double heading_after = std::atan2(forward.y(), forward.x());
  EXPECT_GT(std::abs(heading_after), 0.5);  // the heading stays what the landing left
}

TEST(GroundContact, LiftsOffWhenThrustExceedsWeightAndLandsUnderPower) {
  SimulatorCore sim(x500());
  ActuatorCommand command = sim.make_command();
  command.armed = true;
  command.thrust_n.setConstant(1.2 * x500().hover_thrust_n());
  for (int k = 0; k < 1000; ++k) sim.step(command);
  EXPECT_FALSE(sim.ground().on_ground);
  // 0.2 g up, minus the motor spin-up (tau 12.5 ms): about 0.95 m after 1 s.
  EXPECT_LT(sim.state().position_ned_m.z(), -0.9);
  EXPECT_GT(sim.state().position_ned_m.z(), -1.0);
  EXPECT_LT(sim.state().position_ned_m.head<2>().norm(), 1e-12);

  command.thrust_n.setConstant(0.5 * x500().hover_thrust_n());
  int steps = 0;
  while (sim.ground().touchdown_count == 0 && steps < 10000) {
    sim.step(command);
    ++steps;
  }
  ASSERT_EQ(sim.ground().touchdown_count, 1);
  EXPECT_GT(sim.ground().last_touchdown_speed_m_s, 1.0);
  RecordProperty("powered_touchdown_speed_m_s",
                 testing::figure(sim.ground().last_touchdown_speed_m_s));
  for (int k = 0; k < 1000; ++k) {
    sim.step(command);
    ASSERT_EQ(sim.state().position_ned_m.z(), 0.0);
  }
  EXPECT_TRUE(sim.ground().on_ground);
}

TEST(GroundContact, CanBeSwitchedOff) {
  SimulatorOptions options;
  options.ground.enabled = false;
  SimulatorCore sim(x500(), options);
  const ActuatorCommand off = sim.make_command();
  for (int k = 0; k < 100; ++k) sim.step(off);
  EXPECT_FALSE(sim.ground().on_ground);
  EXPECT_NEAR(sim.state().position_ned_m.z(), 0.5 * kStandardGravity_m_s2 * 0.01, 1e-12);
}

}  // namespace
}  // namespace omni::model
