// The simulator core end to end: hover equilibrium through the actuators, the CoM offset
// switch, tilt thrust loss in the applied wrench, and the step bookkeeping.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "omni/model/physical_constants.hpp"
#include "omni/model/simulator_core.hpp"
#include "physics_test_support.hpp"

namespace omni::model {
namespace {

using testing::at;
using testing::constant;
using testing::hexa;
using testing::x500;

ActuatorCommand hover_command(const SimulatorCore& sim) {
  ActuatorCommand command = sim.make_command();
  command.armed = true;
  command.thrust_n.setConstant(sim.vehicle().hover_thrust_n());
  return command;
}

TEST(SimulatorCore, X500HoversInPlaceForTenSeconds) {
  SimulatorCore sim(x500());
  const RigidBodyState start = at({0.5, -0.5, -2.0});
  sim.reset(start, constant(x500(), x500().hover_thrust_n()), constant(x500(), 0.0));
  const ActuatorCommand command = hover_command(sim);
  for (int k = 0; k < 10000; ++k) sim.step(command);
  const double drift_m = (sim.state().position_ned_m - start.position_ned_m).norm();
  EXPECT_LT(drift_m, 1e-3);
  EXPECT_FALSE(sim.ground().on_ground);
  EXPECT_NEAR(sim.time_s(), 10.0, 1e-12);
  EXPECT_EQ(sim.step_count(), 10000);
  EXPECT_LT(sim.acceleration_ned_m_s2().norm(), 1e-9);
  RecordProperty("drift_m", testing::figure(drift_m));
}

TEST(SimulatorCore, WithMotorsOffTheVehicleFallsAtG) {
  SimulatorCore sim(x500());
  sim.reset(at({0.0, 0.0, -10.0}));
  const ActuatorCommand off = sim.make_command();
  double worst_relative = 0.0;
  for (int k = 0; k < 1400; ++k) {  // 9.61 m: it reaches the ground at 1.428 s
    sim.step(off);
    const double fallen = 0.5 * kStandardGravity_m_s2 * sim.time_s() * sim.time_s();
    worst_relative =
        std::max(worst_relative, std::abs(sim.state().position_ned_m.z() + 10.0 - fallen) / fallen);
  }
  EXPECT_LT(worst_relative, 1e-9);
  EXPECT_EQ(sim.rotor_wrench_frd().force_frd_n, Eigen::Vector3d::Zero());
  EXPECT_FALSE(sim.ground().on_ground);
  EXPECT_NEAR(sim.acceleration_ned_m_s2().z(), kStandardGravity_m_s2, 1e-12);
}

TEST(SimulatorCore, ComOffsetRollsTheHoveringVehicleByMinusCCrossF) {
  VehicleSpec vehicle = x500();
  vehicle.com_offset_frd_m = Eigen::Vector3d(0.0, 0.01, 0.0);
  const Eigen::Vector3d force_frd_n(0.0, 0.0, -vehicle.mass_kg * kStandardGravity_m_s2);
  const Eigen::Vector3d expected_torque_nm = -vehicle.com_offset_frd_m.cross(force_frd_n);
  ASSERT_GT(expected_torque_nm.x(), 0.2);  // 0.2 N*m of right roll

  for (bool enabled : {true, false}) {
    SimulatorOptions options;
    options.com_offset = enabled;
    SimulatorCore sim(vehicle, options);
    sim.reset(at({0.0, 0.0, -2.0}), constant(vehicle, vehicle.hover_thrust_n()),
              constant(vehicle, 0.0));
    sim.step(hover_command(sim));
    // The rotor wrench is about the origin and does not depend on the CoM.
    EXPECT_LT(sim.rotor_wrench_frd().torque_frd_nm.norm(), 1e-12);
    EXPECT_LT((sim.rotor_wrench_frd().force_frd_n - force_frd_n).norm(), 1e-12);
    // omega after one step from rest: J^-1 tau dt (omega x J omega is second order).
    const Eigen::Vector3d torque_nm =
        vehicle.inertia_kg_m2 * sim.state().angular_velocity_frd_rad_s / sim.dt_s();
    const Eigen::Vector3d expected = enabled ? expected_torque_nm : Eigen::Vector3d::Zero();
    EXPECT_LT((torque_nm - expected).norm(), 1e-9);
  }
}

TEST(SimulatorCore, TiltThrustLossReducesTheAppliedForceByTheFactor) {
  // Hexa, all rotors at +0.3 rad: the tangential forces cancel round the ring, the vertical
  // force is 6 T (1 - 0.05 * 0.3) cos(0.3).
  const double thrust_n = 10.0;
  const double tilt_rad = 0.3;
  for (bool loss : {true, false}) {
    SimulatorOptions options;
    options.tilt_thrust_loss = loss;
    SimulatorCore sim(hexa(), options);
    sim.reset(at({0.0, 0.0, -2.0}), constant(hexa(), thrust_n), constant(hexa(), tilt_rad));
    ActuatorCommand command = sim.make_command();
    command.armed = true;
    command.thrust_n.setConstant(thrust_n);
    command.tilt_rad.setConstant(tilt_rad);
    sim.step(command);
    const double factor = loss ? 1.0 - 0.05 * tilt_rad : 1.0;
    EXPECT_NEAR(sim.rotor_wrench_frd().force_frd_n.z(),
                -6.0 * thrust_n * factor * std::cos(tilt_rad), 1e-12);
    EXPECT_LT(sim.rotor_wrench_frd().force_frd_n.head<2>().norm(), 1e-12);
    EXPECT_NEAR(sim.actuators().effective_thrust_n[0], thrust_n * factor, 1e-12);
  }
}

TEST(SimulatorCore, RejectsABadStep) {
  SimulatorOptions options;
  options.dt_s = 0.0;
  EXPECT_THROW(SimulatorCore(x500(), options), std::invalid_argument);
  VehicleSpec empty = x500();
  empty.rotors.clear();
  EXPECT_THROW(SimulatorCore{empty}, std::invalid_argument);
}

}  // namespace
}  // namespace omni::model
