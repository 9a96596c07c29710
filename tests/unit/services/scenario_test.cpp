// Scenario files: every part is optional, and a mistake is named by its field.
#include "omni/hal_sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "omni/hal_sim/disturbance_field.hpp"
#include "omni/model/vehicle_file_error.hpp"

namespace omni::hal_sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, "s.yaml");
  } catch (const model::VehicleFileError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, EveryKeyIsReadIntoItsField) {
  const Scenario s = parse_scenario(R"(
physics: {dt_s: 0.0005, com_offset: false, tilt_thrust_loss: false, lateral_drag_torque: false}
initial: {position_ned_m: [1, 2, -3], yaw_deg: 90}
wind: {force_ned_n: [0.5, 0, 0]}
gusts: {sigma_n: 0.2, time_constant_s: 3}
pulses: [{t_s: 1, duration_s: 0.5, force_ned_n: [0, 1, 0], torque_frd_nm: [0, 0, 0.1]}]
imu: {rate_hz: 500, gyro_noise_density: 0.001}
mocap: {rate_hz: 240, latency_s: 0.01, dropouts: [{t0_s: 2, t1_s: 3}], dropout_mode: invalid,
        dropout_gap_frames: [2, 4], outlier_probability: 0.01, attitude_sigma_deg: 0.2}
)",
                                    "s.yaml");
  EXPECT_EQ(s.physics.dt_s, 0.0005);
  EXPECT_FALSE(s.physics.com_offset);
  EXPECT_EQ(s.physics.lateral_drag, model::LateralDragTorque::kExclude);
  EXPECT_EQ(s.initial.position_ned_m, Eigen::Vector3d(1, 2, -3));
  EXPECT_NEAR(s.initial.yaw_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(s.wind_force_ned_n.x(), 0.5);
  EXPECT_EQ(s.gusts.time_constant_s, 3.0);
  ASSERT_EQ(s.pulses.size(), 1u);
  EXPECT_EQ(s.pulses[0].torque_frd_nm.z(), 0.1);
  EXPECT_EQ(s.imu.rate_hz, 500.0);
  EXPECT_EQ(s.imu.gyro.noise_density_rad_s_sqrt_hz, 0.001);
  EXPECT_EQ(s.mocap.rate_hz, 240.0);
  ASSERT_EQ(s.mocap.scheduled_dropouts.size(), 1u);
  EXPECT_EQ(s.mocap.dropout_mode, MocapDropoutMode::kDeliveredInvalid);
  EXPECT_EQ(s.mocap.dropout_gap_max_frames, 4u);
  EXPECT_NEAR(s.mocap.attitude_sigma_rad, 0.2 * M_PI / 180, 1e-15);
}

TEST(Scenario, AnEmptyMapIsTheCalmDefault) {
  const Scenario s = parse_scenario("{}", "s.yaml");
  EXPECT_EQ(s.physics.dt_s, 1e-3);
  EXPECT_TRUE(s.pulses.empty());
  EXPECT_EQ(s.mocap.rate_hz, 120.0);
}

TEST(Scenario, MistakesAreNamedByTheirField) {
  EXPECT_NE(error_of("physics: {dt: 0.001}").find("physics.dt: unknown key"), std::string::npos)
      << error_of("physics: {dt: 0.001}");
  EXPECT_NE(error_of("physics: {dt_s: 0.5}").find("physics.dt_s"), std::string::npos);
  EXPECT_NE(error_of("physics: {com_offset: maybe}").find("physics.com_offset"), std::string::npos);
  EXPECT_NE(error_of("pulses: [{t_s: 1}]").find("pulses[0]"), std::string::npos);
  EXPECT_NE(error_of("pulses: [{t_s: 1, duration_s: 1, force_ned_n: [1e6, 0, 0]}]")
                .find("pulses[0].force_ned_n"),
            std::string::npos);
  EXPECT_NE(error_of("mocap: {dropout_mode: sometimes}").find("mocap.dropout_mode"),
            std::string::npos);
  // The cross-field checks of the sensor configs name the field as the file spells it.
  EXPECT_NE(error_of("mocap: {dropouts: [{t0_s: 1, t1_s: 2}, {t0_s: 3, t1_s: 2}]}")
                .find("mocap.dropouts[1]: t0_s must be < t1_s"),
            std::string::npos)
      << error_of("mocap: {dropouts: [{t0_s: 1, t1_s: 2}, {t0_s: 3, t1_s: 2}]}");
  EXPECT_NE(error_of("mocap: {dropout_gap_frames: [5, 4]}").find("mocap.dropout_gap_frames: "),
            std::string::npos)
      << error_of("mocap: {dropout_gap_frames: [5, 4]}");
  EXPECT_NE(error_of("imu: {rate_hz: .nan}").find("imu.rate_hz"), std::string::npos);
  EXPECT_NE(error_of("# calm\n").find("is empty, expected a scenario"), std::string::npos)
      << error_of("# calm\n");
  EXPECT_NE(error_of("wind: [1, 2]").find("wind"), std::string::npos);
}

TEST(Scenario, TheDeployedScenariosLoad) {
  for (const char* name : {"calm", "windy", "mocap-trouble"}) {
    EXPECT_NO_THROW(
        load_scenario_file(std::string(OMNI_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml"))
        << name;
  }
  EXPECT_THROW(load_scenario_file("/nonexistent.yaml"), model::VehicleFileError);
}

TEST(DisturbanceField, SumsWindGustsAndPulsesInTheirWindows) {
  Scenario s;
  s.wind_force_ned_n = {1, 0, 0};
  s.pulses.push_back({0.5, 0.1, {0, 2, 0}, {0, 0, 0.3}});
  DisturbanceField calm(s, 1);
  EXPECT_EQ(calm.step(0.0, 1e-3).force_ned_n, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(calm.step(0.55, 1e-3).force_ned_n, Eigen::Vector3d(1, 2, 0));
  EXPECT_EQ(calm.step(0.55, 1e-3).torque_frd_nm.z(), 0.3);
  EXPECT_EQ(calm.step(0.6, 1e-3).force_ned_n, Eigen::Vector3d(1, 0, 0));
}

TEST(DisturbanceField, GustsHaveTheirStatedSpreadAndRepeatPerSeed) {
  Scenario s;
  s.gusts = {0.5, 0.2};
  DisturbanceField a(s, 7), b(s, 7), c(s, 8);
  double sum_sq = 0.0;
  int n = 0;
  bool differs = false;
  for (int k = 0; k < 200000; ++k) {
    const Eigen::Vector3d fa = a.step(k * 1e-3, 1e-3).force_ned_n;
    EXPECT_EQ(fa, b.step(k * 1e-3, 1e-3).force_ned_n);
    differs |= fa != c.step(k * 1e-3, 1e-3).force_ned_n;
    if (k > 2000) {
      sum_sq += fa.squaredNorm();
      n += 3;
    }
  }
  EXPECT_TRUE(differs);
  // 200 s is 1000 correlation times: the spread is within a few percent of sigma.
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.5, 0.05);
}

}  // namespace
}  // namespace omni::hal_sim
