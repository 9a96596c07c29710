// B against the exact forward map: B is the Jacobian of the rotor wrench with respect to
// u = (lat_1, ver_1, ...), and because the wrench is linear in u, B u is the wrench itself.
// The Jacobian is taken by central differences through rotors_from_u(), so the u <-> rotor
// conversions are checked along the way.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <Eigen/SVD>

#include "omni/model/effectiveness_matrix.hpp"
#include "omni/model/rotor_force_split.hpp"
#include "omni/model/rotor_wrench_map.hpp"
#include "physics_test_support.hpp"

namespace omni::model {
namespace {

using testing::hexa;
using testing::x500;

struct RotorSample {
  Eigen::VectorXd thrust_n;
  Eigen::VectorXd tilt_rad;
};

// Thrusts and tilts drawn uniformly inside each rotor's limits.
RotorSample random_rotors(const VehicleSpec& vehicle, std::mt19937& rng) {
  const auto n = static_cast<Eigen::Index>(vehicle.rotors.size());
  RotorSample sample{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const RotorSpec& rotor = vehicle.rotors[static_cast<std::size_t>(i)];
    sample.thrust_n[i] =
        std::uniform_real_distribution<double>(rotor.thrust_min_n, rotor.thrust_max_n)(rng);
    sample.tilt_rad[i] =
        std::uniform_real_distribution<double>(rotor.tilt_min_rad, rotor.tilt_max_rad)(rng);
  }
  return sample;
}

WrenchVector wrench_of_u(const RotorWrenchMap& map, const Eigen::VectorXd& u) {
  Eigen::VectorXd thrust_n;
  Eigen::VectorXd tilt_rad;
  rotors_from_u(u, thrust_n, tilt_rad);
  return map.wrench(thrust_n, tilt_rad).as_vector();
}

EffectivenessMatrix finite_difference_jacobian(const RotorWrenchMap& map,
                                               const Eigen::VectorXd& u) {
  constexpr double kStep = 1e-4;  // N; the map is linear, so only rounding limits the step
  EffectivenessMatrix jacobian(6, u.size());
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    Eigen::VectorXd plus = u;
    Eigen::VectorXd minus = u;
    plus[k] += kStep;
    minus[k] -= kStep;
    jacobian.col(k) = (wrench_of_u(map, plus) - wrench_of_u(map, minus)) / (2.0 * kStep);
  }
  return jacobian;
}

void expect_b_is_the_jacobian(const VehicleSpec& vehicle, LateralDragTorque lateral_drag) {
  const RotorWrenchMap map(vehicle, lateral_drag);
  const EffectivenessMatrix b = effectiveness_matrix(vehicle, {.lateral_drag = lateral_drag});
  ASSERT_EQ(b.cols(), 2 * static_cast<Eigen::Index>(vehicle.rotors.size()));
  std::mt19937 rng(20240611);
  double worst_jacobian = 0.0;
  double worst_linearity = 0.0;
  for (int trial = 0; trial < 25; ++trial) {
    const RotorSample rotors = random_rotors(vehicle, rng);
    Eigen::VectorXd u;
    u_from_rotors(rotors.thrust_n, rotors.tilt_rad, u);
    const EffectivenessMatrix jacobian = finite_difference_jacobian(map, u);
    worst_jacobian = std::max(worst_jacobian, (jacobian - b).cwiseAbs().maxCoeff());
    const WrenchVector exact = map.wrench(rotors.thrust_n, rotors.tilt_rad).as_vector();
    worst_linearity = std::max(worst_linearity, (b * u - exact).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_jacobian, 1e-6);
  EXPECT_LT(worst_linearity, 1e-12);
  ::testing::Test::RecordProperty("worst_jacobian_error", testing::figure(worst_jacobian));
  ::testing::Test::RecordProperty("worst_linearity_error", testing::figure(worst_linearity));
}

TEST(EffectivenessMatrix, IsTheForwardMapJacobianForTheX500WithLateralDrag) {
  expect_b_is_the_jacobian(x500(), LateralDragTorque::kInclude);
}

TEST(EffectivenessMatrix, IsTheForwardMapJacobianForTheX500WithoutLateralDrag) {
  expect_b_is_the_jacobian(x500(), LateralDragTorque::kExclude);
}

TEST(EffectivenessMatrix, IsTheForwardMapJacobianForTheHexaWithLateralDrag) {
  expect_b_is_the_jacobian(hexa(), LateralDragTorque::kInclude);
}

TEST(EffectivenessMatrix, IsTheForwardMapJacobianForTheHexaWithoutLateralDrag) {
  expect_b_is_the_jacobian(hexa(), LateralDragTorque::kExclude);
}

TEST(EffectivenessMatrix, TheCheckTellsTheTwoDragVariantsApart) {
  // The lateral drag term is k_Q/k_T * k_x = 0.0113 per newton of lateral force on the X500:
  // far above the 1e-6 the Jacobian check resolves, so the check above is not vacuous.
  const RotorWrenchMap with_drag(x500(), LateralDragTorque::kInclude);
  const EffectivenessMatrix without =
      effectiveness_matrix(x500(), {.lateral_drag = LateralDragTorque::kExclude});
  std::mt19937 rng(7);
  const RotorSample rotors = random_rotors(x500(), rng);
  Eigen::VectorXd u;
  u_from_rotors(rotors.thrust_n, rotors.tilt_rad, u);
  const double difference =
      (finite_difference_jacobian(with_drag, u) - without).cwiseAbs().maxCoeff();
  EXPECT_NEAR(difference, 0.016 * std::sqrt(0.5), 1e-6);
}

TEST(EffectivenessMatrix, MomentReferenceMovesTheTorqueRows) {
  const Eigen::Vector3d com_frd_m(0.01, -0.02, 0.03);
  const EffectivenessMatrix about_com =
      effectiveness_matrix(hexa(), {LateralDragTorque::kInclude, com_frd_m});
  const RotorWrenchMap map(hexa());
  std::mt19937 rng(3);
  const RotorSample rotors = random_rotors(hexa(), rng);
  Eigen::VectorXd u;
  u_from_rotors(rotors.thrust_n, rotors.tilt_rad, u);
  const WrenchVector expected =
      map.wrench(rotors.thrust_n, rotors.tilt_rad).about_point(com_frd_m).as_vector();
  EXPECT_LT((about_com * u - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EffectivenessMatrix, SignsFollowFrdWithThrustUp) {
  // X500 rotor 1 sits front-right and spins ccw. Its vertical force (up, -z) lifts the right
  // side and the nose: roll left (-x), pitch up (+y); its drag yaws the nose right (+z).
  const EffectivenessMatrix b = effectiveness_matrix(x500());
  const Eigen::Index ver = vertical_index(0);
  EXPECT_LT(b(0, ver), 0.0);
  EXPECT_GT(b(1, ver), 0.0);
  EXPECT_NEAR(b(2, ver), 0.016, 1e-15);
  EXPECT_EQ(Eigen::Vector3d(b.col(ver).tail<3>()), Eigen::Vector3d(0.0, 0.0, -1.0));
  // Rotor 3 (front-left, cw) yaws the other way.
  EXPECT_NEAR(b(2, vertical_index(2)), -0.016, 1e-15);
}

TEST(EffectivenessMatrix, HasFullRankForBothVehicles) {
  for (const VehicleSpec* vehicle : {&x500(), &hexa()}) {
    for (LateralDragTorque drag : {LateralDragTorque::kInclude, LateralDragTorque::kExclude}) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
          effectiveness_matrix(*vehicle, {.lateral_drag = drag}));
      EXPECT_GT(svd.singularValues().minCoeff(), 0.1);
    }
  }
}

TEST(RotorForceSplit, RoundTripsThroughU) {
  std::mt19937 rng(11);
  const RotorSample rotors = random_rotors(hexa(), rng);
  Eigen::VectorXd u;
  u_from_rotors(rotors.thrust_n, rotors.tilt_rad, u);
  ASSERT_EQ(u.size(), 12);
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(u[lateral_index(i)], rotors.thrust_n[i] * std::sin(rotors.tilt_rad[i]));
    EXPECT_DOUBLE_EQ(u[vertical_index(i)], rotors.thrust_n[i] * std::cos(rotors.tilt_rad[i]));
  }
  Eigen::VectorXd thrust_n;
  Eigen::VectorXd tilt_rad;
  rotors_from_u(u, thrust_n, tilt_rad);
  EXPECT_LT((thrust_n - rotors.thrust_n).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((tilt_rad - rotors.tilt_rad).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(RotorForceSplit, ZeroThrustComesBackUntilted) {
  Eigen::VectorXd thrust_n;
  Eigen::VectorXd tilt_rad;
  rotors_from_u(Eigen::VectorXd::Zero(8), thrust_n, tilt_rad);
  EXPECT_EQ(thrust_n, Eigen::VectorXd::Zero(4));
  EXPECT_EQ(tilt_rad, Eigen::VectorXd::Zero(4));
}

TEST(RotorForceSplit, SpeedIsTheSquareRootOfThrustOverKT) {
  // DESIGN §6: Omega_max ~ 1233 rad/s at 13 N on the X500.
  EXPECT_NEAR(rotor_speed_rad_s(x500().rotors[0], 13.0), 1233.17, 0.01);
  EXPECT_EQ(rotor_speed_rad_s(x500().rotors[0], -1.0), 0.0);
  Eigen::VectorXd speed;
  rotor_speeds_rad_s(hexa(), Eigen::VectorXd::Constant(6, 15.0), speed);
  ASSERT_EQ(speed.size(), 6);
  EXPECT_NEAR(speed[5], std::sqrt(15.0 / 1.2e-5), 1e-9);
}

TEST(RotorForceSplit, MismatchedSizesThrow) {
  Eigen::VectorXd out;
  Eigen::VectorXd out2;
  EXPECT_THROW(u_from_rotors(Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(3), out),
               std::invalid_argument);
  EXPECT_THROW(rotors_from_u(Eigen::VectorXd::Zero(7), out, out2), std::invalid_argument);
  const RotorWrenchMap map(x500());
  EXPECT_THROW(map.wrench(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)),
               std::invalid_argument);
}

}  // namespace
}  // namespace omni::model
