// Per-rotor unit vectors: the thrust direction at a tilt, and the tangential axis it tips to.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "omni/model/rotor_geometry.hpp"
#include "physics_test_support.hpp"

namespace omni::model {
namespace {

using testing::hexa;
using testing::x500;

constexpr double kTight = 1e-12;

TEST(RotorGeometry, X500FrontRightTipsTowardsRearRight) {
  const RotorGeometry rotor = RotorGeometry::from_spec(x500().rotors[0]);
  const double k = std::numbers::sqrt2 / 2.0;
  EXPECT_LT((rotor.tilt_axis_frd - Eigen::Vector3d(k, k, 0.0)).norm(), 1e-8);
  EXPECT_LT((rotor.tangential_frd - Eigen::Vector3d(-k, k, 0.0)).norm(), 1e-8);
  EXPECT_EQ(rotor.spin, 1.0);
  EXPECT_DOUBLE_EQ(rotor.k_Q_over_k_T_m, 0.016);
  EXPECT_LT((rotor.thrust_direction_frd(0.0) - Eigen::Vector3d(0.0, 0.0, -1.0)).norm(), kTight);
  EXPECT_LT((rotor.thrust_direction_frd(std::numbers::pi / 2.0) - rotor.tangential_frd).norm(),
            kTight);
}

TEST(RotorGeometry, PositiveTiltIsARightHandedRotationAboutTheTiltAxis) {
  for (const VehicleSpec* vehicle : {&x500(), &hexa()}) {
    for (const RotorSpec& spec : vehicle->rotors) {
      const RotorGeometry rotor = RotorGeometry::from_spec(spec);
      for (double tilt : {-0.7, -0.2, 0.0, 0.1, 0.5, 1.2}) {
        const Eigen::Vector3d rotated =
            Eigen::AngleAxisd(tilt, rotor.tilt_axis_frd) * neutral_thrust_direction_frd();
        const Eigen::Vector3d n = rotor.thrust_direction_frd(tilt);
        EXPECT_LT((n - rotated).norm(), kTight);
        EXPECT_NEAR(n.norm(), 1.0, kTight);
        EXPECT_NEAR(n.dot(rotor.tilt_axis_frd), 0.0, kTight);
        EXPECT_LT((n - thrust_direction_frd(spec, tilt)).norm(), kTight);
      }
    }
  }
}

TEST(RotorGeometry, TangentialAxisIsHorizontalAndPerpendicularToTheArm) {
  for (const VehicleSpec* vehicle : {&x500(), &hexa()}) {
    for (const RotorSpec& spec : vehicle->rotors) {
      const Eigen::Vector3d t = tangential_axis_frd(spec);
      const Eigen::Vector3d arm = spec.position_frd_m.normalized();
      EXPECT_NEAR(t.norm(), 1.0, kTight);
      EXPECT_NEAR(t.z(), 0.0, kTight);
      EXPECT_NEAR(t.dot(arm), 0.0, 1e-9);
      // Along the arm, t = e_z x arm: a positive tilt pushes every rotor the same way round,
      // clockwise seen from above, which is a positive (nose-right) yaw torque.
      EXPECT_NEAR(spec.position_frd_m.cross(t).z(), spec.position_frd_m.norm(), 1e-9);
    }
  }
}

TEST(RotorGeometry, ATiltAxisWithAVerticalPartIsProjectedToHorizontal) {
  RotorSpec spec;
  spec.position_frd_m = Eigen::Vector3d(0.0, 0.3, 0.0);
  spec.tilt_axis_frd = Eigen::Vector3d(0.0, 2.0, 1.0);
  const RotorGeometry rotor = RotorGeometry::from_spec(spec);
  EXPECT_LT((rotor.tilt_axis_frd - Eigen::Vector3d::UnitY()).norm(), kTight);
  EXPECT_LT((rotor.tangential_frd - Eigen::Vector3d(-1.0, 0.0, 0.0)).norm(), kTight);
}

}  // namespace
}  // namespace omni::model
