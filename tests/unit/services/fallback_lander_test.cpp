// The HAL's stand-in for PX4's own landing: from a hover it comes down
// softly, upright and close to where it took over, then stops the motors.
#include "omni/hal_sim/fallback_lander.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "omni/model/physical_constants.hpp"
#include "omni/model/simulator_core.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::hal_sim {
namespace {

model::VehicleSpec vehicle(const char* file) {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) + "/deploy/vehicles/" + file);
}

struct Landing {
  bool landed = false;
  double time_s = 0.0;
  double touchdown_speed_m_s = 0.0;
  double max_tilt_deg = 0.0;
  double drift_m = 0.0;
  double final_z_m = 0.0;
};

Landing land_from(const model::VehicleSpec& v, const model::RigidBodyState& start) {
  model::SimulatorCore sim(v);
  const auto n = static_cast<Eigen::Index>(v.rotors.size());
  sim.reset(start, Eigen::VectorXd::Constant(n, v.mass_kg * model::kStandardGravity_m_s2 / n),
            Eigen::VectorXd::Zero(n));
  FallbackLander lander(v);
  lander.engage(sim.state());
  model::ActuatorCommand cmd = sim.make_command();
  Landing out;
  for (int k = 0; k < 30000 && !lander.landed(); ++k) {
    lander.command(sim.state(), sim.ground().on_ground, sim.dt_s(), cmd);
    sim.step(cmd);
    const Eigen::Vector3d z = sim.state().attitude * Eigen::Vector3d::UnitZ();
    out.max_tilt_deg =
        std::max(out.max_tilt_deg, std::acos(std::clamp(z.z(), -1.0, 1.0)) * 180 / M_PI);
  }
  out.landed = lander.landed();
  out.time_s = sim.time_s();
  out.touchdown_speed_m_s = sim.ground().last_touchdown_speed_m_s;
  out.drift_m = (sim.state().position_ned_m - start.position_ned_m).head<2>().norm();
  out.final_z_m = sim.state().position_ned_m.z();
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_EQ(sim.actuators().tilt_rad[i], 0.0);
  return out;
}

TEST(FallbackLander, LandsTheX500SoftlyUprightAndInPlace) {
  model::RigidBodyState start;
  start.position_ned_m = {1.0, -2.0, -3.0};
  const Landing l = land_from(vehicle("x500-gimbal.yaml"), start);
  ASSERT_TRUE(l.landed) << "still flying after " << l.time_s << " s";
  EXPECT_LT(l.touchdown_speed_m_s, 1.0);
  EXPECT_GT(l.touchdown_speed_m_s, 0.3) << "it should descend, not hover";
  EXPECT_LT(l.max_tilt_deg, 10.0);
  EXPECT_LT(l.drift_m, 0.05);
  EXPECT_NEAR(l.final_z_m, 0.0, 1e-3);
  EXPECT_LT(l.time_s, 3.0 / 0.7 + 3.0);
}

TEST(FallbackLander, TakesOverFromAMovingTiltedVehicle) {
  model::RigidBodyState start;
  start.position_ned_m = {0.0, 0.0, -2.0};
  start.velocity_ned_m_s = {1.0, 0.5, -0.3};
  start.attitude = Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()) *
                   Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ());
  const Landing l = land_from(vehicle("x500-gimbal.yaml"), start);
  ASSERT_TRUE(l.landed);
  EXPECT_LT(l.touchdown_speed_m_s, 1.0);
  EXPECT_LT(l.max_tilt_deg, 25.0);
  EXPECT_LT(l.drift_m, 1.5);
}

TEST(FallbackLander, LandsTheHexarotorToo) {
  model::RigidBodyState start;
  start.position_ned_m = {0.0, 0.0, -2.0};
  const Landing l = land_from(vehicle("hexa-gimbal.yaml"), start);
  ASSERT_TRUE(l.landed);
  EXPECT_LT(l.touchdown_speed_m_s, 1.0);
  EXPECT_LT(l.max_tilt_deg, 10.0);
}

TEST(FallbackLander, DisengagedItCommandsMotorsOff) {
  const auto v = vehicle("x500-gimbal.yaml");
  FallbackLander lander(v);
  model::ActuatorCommand cmd(4);
  cmd.thrust_n.setConstant(3.0);
  lander.command(model::RigidBodyState{}, false, 1e-3, cmd);
  EXPECT_FALSE(cmd.armed);
  EXPECT_EQ(cmd.thrust_n.sum(), 0.0);
}

}  // namespace
}  // namespace omni::hal_sim
