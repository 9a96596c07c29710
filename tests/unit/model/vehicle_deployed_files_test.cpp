// The vehicle files under deploy/vehicles/ load with the values their sources give.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <set>

#include "omni/model/physical_constants.hpp"
#include "omni/model/vehicle.hpp"
#include "vehicle_test_support.hpp"

namespace omni::model {
namespace {

using testing::source_path;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

int spin_sum(const VehicleSpec& vehicle) {
  return std::accumulate(vehicle.rotors.begin(), vehicle.rotors.end(), 0,
                         [](int sum, const RotorSpec& rotor) { return sum + rotor.spin; });
}

double azimuth_deg(const RotorSpec& rotor) {
  return std::atan2(rotor.position_frd_m.y(), rotor.position_frd_m.x()) / kRadPerDeg;
}

class X500File : public ::testing::Test {
 protected:
  const VehicleSpec vehicle = load_vehicle_file(source_path("deploy/vehicles/x500-gimbal.yaml"));
};

TEST_F(X500File, BodyValuesMatchTheDesignTable) {
  EXPECT_EQ(vehicle.name, "x500-gimbal");
  EXPECT_DOUBLE_EQ(vehicle.mass_kg, 2.045);
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  inertia.diagonal() << 0.0285, 0.0285, 0.054;
  EXPECT_EQ(vehicle.inertia_kg_m2, inertia);
  EXPECT_EQ(vehicle.com_offset_frd_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(vehicle.drag_translational, Eigen::Matrix3d::Zero());
  EXPECT_EQ(vehicle.drag_rotational, Eigen::Matrix3d::Zero());
  EXPECT_DOUBLE_EQ(vehicle.thrust_curve_factor, 1.0);
  EXPECT_DOUBLE_EQ(vehicle.tilt_thrust_loss_per_rad, 0.0);
  EXPECT_EQ(vehicle.geofence.min_ned_m, Eigen::Vector3d(-5.0, -5.0, -3.0));
  EXPECT_EQ(vehicle.geofence.max_ned_m, Eigen::Vector3d(5.0, 5.0, 0.5));
  EXPECT_DOUBLE_EQ(vehicle.hover_thrust_n(), 2.045 * kStandardGravity_m_s2 / 4.0);
}

TEST_F(X500File, RotorsFollowThePapersNumberingInAnXAt250mm) {
  ASSERT_EQ(vehicle.rotors.size(), 4u);
  // Paper = PX4 quad-X: 1 front-right, 2 rear-left, 3 front-left, 4 rear-right.
  const double expected_azimuth_deg[] = {45.0, -135.0, -45.0, 135.0};
  for (std::size_t i = 0; i < 4; ++i) {
    const RotorSpec& rotor = vehicle.rotors[i];
    SCOPED_TRACE("rotor " + std::to_string(i + 1));
    EXPECT_NEAR(rotor.position_frd_m.norm(), 0.25, 1e-8);
    EXPECT_NEAR(std::abs(rotor.position_frd_m.x()), 0.25 * std::numbers::sqrt2 / 2.0, 1e-8);
    EXPECT_DOUBLE_EQ(rotor.position_frd_m.z(), 0.0);
    EXPECT_NEAR(azimuth_deg(rotor), expected_azimuth_deg[i], 1e-6);
  }
}

TEST_F(X500File, DiagonalPairsSpinTheSameWayAndSpinsCancel) {
  ASSERT_EQ(vehicle.rotors.size(), 4u);
  EXPECT_EQ(vehicle.rotors[0].spin, +1);  // ccw: the paper's Omega_1 > 0
  EXPECT_EQ(vehicle.rotors[1].spin, +1);
  EXPECT_EQ(vehicle.rotors[2].spin, -1);
  EXPECT_EQ(vehicle.rotors[3].spin, -1);
  EXPECT_EQ(spin_sum(vehicle), 0);
  // 1-2 and 3-4 are the diagonals.
  EXPECT_TRUE(vehicle.rotors[1].position_frd_m.isApprox(-vehicle.rotors[0].position_frd_m));
  EXPECT_TRUE(vehicle.rotors[3].position_frd_m.isApprox(-vehicle.rotors[2].position_frd_m));
}

TEST_F(X500File, RotorDefaultsReachEveryRotorWithAnglesInRadians) {
  for (std::size_t i = 0; i < vehicle.rotors.size(); ++i) {
    const RotorSpec& rotor = vehicle.rotors[i];
    SCOPED_TRACE("rotor " + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(rotor.k_T_n_per_rad2_s2, 8.54858e-6);
    EXPECT_DOUBLE_EQ(rotor.k_Q_over_k_T_m, 0.016);
    EXPECT_DOUBLE_EQ(rotor.thrust_max_n, 13.0);
    EXPECT_DOUBLE_EQ(rotor.thrust_min_n, 0.5);
    EXPECT_DOUBLE_EQ(rotor.tilt_min_rad, -40.0 * kRadPerDeg);
    EXPECT_DOUBLE_EQ(rotor.tilt_max_rad, 40.0 * kRadPerDeg);
    EXPECT_NEAR(rotor.tilt_max_rad, 0.6981317007977318, 1e-15);
    EXPECT_DOUBLE_EQ(rotor.motor_tau_up_s, 0.0125);
    EXPECT_DOUBLE_EQ(rotor.motor_tau_down_s, 0.025);
    EXPECT_DOUBLE_EQ(rotor.servo_rate_max_rad_s, 20.94);
    EXPECT_DOUBLE_EQ(rotor.servo_tau_s, 0.0);
    EXPECT_DOUBLE_EQ(rotor.servo_trim_rad, 0.0);
    EXPECT_EQ(rotor.servo_direction, 1);
    EXPECT_EQ(rotor.motor_output, static_cast<int>(i));
    EXPECT_EQ(rotor.servo_output, static_cast<int>(i));
  }
  // About 1233 rad/s at full thrust, as the design notes say.
  EXPECT_NEAR(std::sqrt(13.0 / vehicle.rotors[0].k_T_n_per_rad2_s2), 1233.0, 1.0);
}

TEST_F(X500File, TiltAxesRunAlongTheArms) {
  for (const RotorSpec& rotor : vehicle.rotors) {
    const Eigen::Vector3d arm = rotor.position_frd_m.normalized();
    EXPECT_NEAR(rotor.tilt_axis_frd.norm(), 1.0, 1e-12);
    EXPECT_TRUE(rotor.tilt_axis_frd.isApprox(arm, 1e-12));
  }
}

class HexaFile : public ::testing::Test {
 protected:
  const VehicleSpec vehicle = load_vehicle_file(source_path("deploy/vehicles/hexa-gimbal.yaml"));
};

TEST_F(HexaFile, SixRotorsInARingWithAlternatingSpin) {
  EXPECT_EQ(vehicle.name, "hexa-gimbal");
  ASSERT_EQ(vehicle.rotors.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const RotorSpec& rotor = vehicle.rotors[i];
    SCOPED_TRACE("rotor " + std::to_string(i + 1));
    EXPECT_NEAR(rotor.position_frd_m.norm(), 0.3, 1e-8);
    const double expected_deg = std::remainder(30.0 + 60.0 * static_cast<double>(i), 360.0);
    EXPECT_NEAR(azimuth_deg(rotor), expected_deg, 1e-6);
    EXPECT_EQ(rotor.spin, i % 2 == 0 ? +1 : -1);
    EXPECT_TRUE(rotor.tilt_axis_frd.isApprox(rotor.position_frd_m.normalized(), 1e-12));
    EXPECT_DOUBLE_EQ(rotor.tilt_max_rad, 30.0 * kRadPerDeg);
    EXPECT_DOUBLE_EQ(rotor.servo_tau_s, 0.02);
    EXPECT_EQ(rotor.servo_direction, i >= 3 ? -1 : +1);
  }
  EXPECT_EQ(spin_sum(vehicle), 0);
  EXPECT_DOUBLE_EQ(vehicle.rotors[1].servo_trim_rad, 1.5 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(vehicle.rotors[0].servo_trim_rad, 0.0);
}

TEST_F(HexaFile, DragAndThrustLossAreRead) {
  EXPECT_EQ(vehicle.drag_translational.diagonal(), Eigen::Vector3d(0.25, 0.25, 0.4));
  EXPECT_TRUE(vehicle.drag_translational.isDiagonal());
  EXPECT_EQ(vehicle.drag_rotational.diagonal(), Eigen::Vector3d(0.004, 0.004, 0.006));
  EXPECT_DOUBLE_EQ(vehicle.tilt_thrust_loss_per_rad, 0.05);
  EXPECT_DOUBLE_EQ(vehicle.hover_thrust_n(), 3.1 * kStandardGravity_m_s2 / 6.0);
}

// Every file shipped for deployment must load, whoever adds it.
TEST(DeployedVehicleFiles, AllLoadWithUniqueOutputsAndBalancedSpin) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("deploy/vehicles"))) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ++files;
    const VehicleSpec vehicle = load_vehicle_file(entry.path());
    EXPECT_GE(vehicle.rotors.size(), static_cast<std::size_t>(kMinRotors));
    EXPECT_LE(vehicle.rotors.size(), static_cast<std::size_t>(kMaxRotors));
    std::set<int> motors;
    std::set<int> servos;
    for (const RotorSpec& rotor : vehicle.rotors) {
      motors.insert(rotor.motor_output);
      servos.insert(rotor.servo_output);
    }
    EXPECT_EQ(motors.size(), vehicle.rotors.size());
    EXPECT_EQ(servos.size(), vehicle.rotors.size());
    EXPECT_EQ(spin_sum(vehicle), 0);
    EXPECT_TRUE(vehicle.geofence.contains(Eigen::Vector3d::Zero()));
  }
  EXPECT_GE(files, 2);
}

}  // namespace
}  // namespace omni::model
