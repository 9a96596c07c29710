// The rigid-body model and its RK4 integrator: exact cases (free fall, hover), the order of
// convergence, conservation laws and the intermediate-axis instability of a torque-free body,
// the CoM offset, and the drag convention.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "omni/model/physical_constants.hpp"
#include "omni/model/rigid_body_dynamics.hpp"
#include "omni/model/rotor_wrench_map.hpp"
#include "physics_test_support.hpp"

namespace omni::model {
namespace {

using testing::constant;
using testing::x500;

constexpr double kG = kStandardGravity_m_s2;

RigidBodyState at(const Eigen::Vector3d& position_ned_m) {
  RigidBodyState state;
  state.position_ned_m = position_ned_m;
  return state;
}

TEST(RigidBodyDynamics, FreeFallFollowsHalfGTSquared) {
  const RigidBodyDynamics dynamics(RigidBodyParams::from_vehicle(x500()));
  RigidBodyState state = at({0.0, 0.0, -10.0});
  const double dt = 1e-3;
  double worst_relative = 0.0;
  for (int k = 1; k <= 1400; ++k) {
    dynamics.step(state, Wrench{}, Disturbance{}, dt);
    const double t = k * dt;
    const double fallen = 0.5 * kG * t * t;
    worst_relative =
        std::max(worst_relative, std::abs(state.position_ned_m.z() + 10.0 - fallen) / fallen);
    ASSERT_NEAR(state.velocity_ned_m_s.z(), kG * t, 1e-9 * kG * t);
  }
  EXPECT_LT(worst_relative, 1e-9);
  EXPECT_EQ(state.position_ned_m.head<2>(), Eigen::Vector2d::Zero());
  RecordProperty("worst_relative_error", testing::figure(worst_relative));
}

TEST(RigidBodyDynamics, X500HoverWithQuarterWeightPerRotorDoesNotDrift) {
  const RigidBodyDynamics dynamics(RigidBodyParams::from_vehicle(x500()));
  const RotorWrenchMap map(x500());
  const Wrench hover = map.wrench(constant(x500(), x500().hover_thrust_n()), constant(x500(), 0.0));
  RigidBodyState state = at({0.0, 0.0, -2.0});
  const Eigen::Vector3d start = state.position_ned_m;
  for (int k = 0; k < 10000; ++k) dynamics.step(state, hover, Disturbance{}, 1e-3);
  const double drift_m = (state.position_ned_m - start).norm();
  EXPECT_LT(drift_m, 1e-3);
  EXPECT_LT(state.attitude.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
  RecordProperty("drift_m", testing::figure(drift_m));
}

// A torque-free asymmetric body: principal moments 0.02, 0.03, 0.05 rotated off the body axes
// so the full inertia tensor is exercised.
RigidBodyParams tumbling_body() {
  RigidBodyParams p;
  p.mass_kg = 1.5;
  const Eigen::Matrix3d axes = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  p.inertia_kg_m2 = axes * Eigen::Vector3d(0.02, 0.03, 0.05).asDiagonal() * axes.transpose();
  p.gravity_ned_m_s2.setZero();
  return p;
}

RigidBodyState spinning(const Eigen::Vector3d& omega_frd_rad_s) {
  RigidBodyState state;
  state.angular_velocity_frd_rad_s = omega_frd_rad_s;
  return state;
}

RigidBodyState integrate(const RigidBodyDynamics& dynamics, RigidBodyState state, double dt,
                         double duration) {
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) dynamics.step(state, Wrench{}, Disturbance{}, dt);
  return state;
}

double state_error(const RigidBodyState& a, const RigidBodyState& b) {
  return (a.angular_velocity_frd_rad_s - b.angular_velocity_frd_rad_s).norm() +
         a.attitude.angularDistance(b.attitude);
}

TEST(RigidBodyDynamics, Rk4ConvergesAtFourthOrderOnATumblingBody) {
  const RigidBodyDynamics dynamics(tumbling_body());
  const RigidBodyState initial = spinning({2.0, -1.0, 3.0});
  const double duration = 2.0;
  const double dt = 0.02;
  const RigidBodyState reference = integrate(dynamics, initial, dt / 64.0, duration);
  const double e1 = state_error(integrate(dynamics, initial, dt, duration), reference);
  const double e2 = state_error(integrate(dynamics, initial, dt / 2.0, duration), reference);
  const double e4 = state_error(integrate(dynamics, initial, dt / 4.0, duration), reference);
  const double order_1_2 = std::log2(e1 / e2);
  const double order_2_4 = std::log2(e2 / e4);
  EXPECT_GT(e4, 1e-12);  // still above rounding, so the ratio measures truncation
  EXPECT_NEAR(order_1_2, 4.0, 0.3);
  EXPECT_NEAR(order_2_4, 4.0, 0.3);
  RecordProperty("errors",
                 testing::figure(e1) + " " + testing::figure(e2) + " " + testing::figure(e4));
  RecordProperty("order", testing::figure(order_1_2) + " " + testing::figure(order_2_4));
}

TEST(RigidBodyDynamics, TorqueFreeSpinConservesAngularMomentumAndEnergy) {
  const RigidBodyDynamics dynamics(tumbling_body());
  RigidBodyState state = spinning({2.0, -1.0, 3.0});
  const Eigen::Vector3d momentum = dynamics.angular_momentum_ned(state);
  const double energy = dynamics.rotational_energy_j(state);
  double worst_momentum = 0.0;
  double worst_energy = 0.0;
  for (int k = 0; k < 5000; ++k) {
    dynamics.step(state, Wrench{}, Disturbance{}, 1e-3);
    worst_momentum = std::max(
        worst_momentum, (dynamics.angular_momentum_ned(state) - momentum).norm() / momentum.norm());
    worst_energy =
        std::max(worst_energy, std::abs(dynamics.rotational_energy_j(state) - energy) / energy);
  }
  EXPECT_LT(worst_momentum, 1e-9);
  EXPECT_LT(worst_energy, 1e-9);
  EXPECT_NEAR(state.attitude.norm(), 1.0, 1e-15);
  RecordProperty("relative_drift",
                 testing::figure(worst_momentum) + " " + testing::figure(worst_energy));
}

// Spin at 10 rad/s about one principal axis of J = diag(0.01, 0.02, 0.03) with 1e-6 rad/s on
// the other two: the intermediate axis grows the perturbation at
// 10 sqrt((J2 - J1)(J3 - J2) / (J1 J3)) = 5.8 /s and flips within a few seconds (the
// Dzhanibekov effect); the minor and major axes stay put.
struct SpinResult {
  double min_axis_alignment;  // min over time of (body spin axis in world) . L_hat
  double min_spin_component;  // min over time of omega along the spin axis / initial
  double first_flip_s;        // when omega along the spin axis first turned negative
};

SpinResult spin_about(int axis, double duration_s) {
  RigidBodyParams p;
  p.inertia_kg_m2 = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  p.gravity_ned_m_s2.setZero();
  const RigidBodyDynamics dynamics(p);
  Eigen::Vector3d omega = Eigen::Vector3d::Constant(1e-6);
  omega[axis] = 10.0;
  RigidBodyState state = spinning(omega);
  const Eigen::Vector3d momentum_direction = dynamics.angular_momentum_ned(state).normalized();
  SpinResult result{1.0, 1.0, -1.0};
  for (int k = 0; k < std::lround(duration_s / 1e-3); ++k) {
    dynamics.step(state, Wrench{}, Disturbance{}, 1e-3);
    const Eigen::Vector3d axis_ned = state.attitude * Eigen::Vector3d::Unit(axis);
    result.min_axis_alignment =
        std::min(result.min_axis_alignment, axis_ned.dot(momentum_direction));
    result.min_spin_component =
        std::min(result.min_spin_component, state.angular_velocity_frd_rad_s[axis] / 10.0);
    if (result.first_flip_s < 0.0 && state.angular_velocity_frd_rad_s[axis] < 0.0) {
      result.first_flip_s = (k + 1) * 1e-3;
    }
  }
  return result;
}

TEST(RigidBodyDynamics, SpinAboutTheIntermediateAxisFlips) {
  const SpinResult result = spin_about(1, 6.0);
  EXPECT_LT(result.min_axis_alignment, -0.99);
  EXPECT_LT(result.min_spin_component, -0.99);
  EXPECT_GT(result.first_flip_s, 1.0);  // it takes the growth from 1e-6 first
  RecordProperty("min_alignment", testing::figure(result.min_axis_alignment));
  RecordProperty("first_flip_s", testing::figure(result.first_flip_s));
}

TEST(RigidBodyDynamics, SpinAboutTheMinorAndMajorAxesIsStable) {
  for (int axis : {0, 2}) {
    SCOPED_TRACE(::testing::Message() << "axis " << axis);
    const SpinResult result = spin_about(axis, 4.0);
    EXPECT_GT(result.min_axis_alignment, 1.0 - 1e-10);
    EXPECT_GT(result.min_spin_component, 1.0 - 1e-10);
    EXPECT_LT(result.first_flip_s, 0.0);
    RecordProperty(axis == 0 ? "minor_axis_min_alignment" : "major_axis_min_alignment",
                   testing::figure(result.min_axis_alignment - 1.0));
  }
}

TEST(RigidBodyDynamics, ComOffsetTurnsCentredThrustIntoTorqueMinusCCrossF) {
  const Wrench hover{Eigen::Vector3d(0.0, 0.0, -x500().mass_kg * kG), Eigen::Vector3d::Zero()};
  // CoM 1 cm to the right: the right side is heavy, so centred thrust rolls right (+x FRD).
  // CoM 2 cm forward: nose heavy, pitch down (-y FRD).
  const struct {
    Eigen::Vector3d com_frd_m;
    Eigen::Vector3d expected_torque_nm;
  } cases[] = {
      {{0.0, 0.01, 0.0}, {0.01 * x500().mass_kg * kG, 0.0, 0.0}},
      {{0.02, 0.0, 0.0}, {0.0, -0.02 * x500().mass_kg * kG, 0.0}},
  };
  for (const auto& c : cases) {
    RigidBodyParams p = RigidBodyParams::from_vehicle(x500());
    p.com_offset_frd_m = c.com_frd_m;
    const RigidBodyDynamics dynamics(p);
    const RigidBodyState state = at({0.0, 0.0, -1.0});
    const RigidBodyAccelerations a = dynamics.accelerations(state, hover, Disturbance{});
    const Eigen::Vector3d torque_about_com = p.inertia_kg_m2 * a.angular_frd_rad_s2;
    EXPECT_LT((torque_about_com - c.expected_torque_nm).norm(), 1e-12);
    EXPECT_LT((torque_about_com + c.com_frd_m.cross(hover.force_frd_n)).norm(), 1e-12);
    // The CoM itself is in equilibrium: thrust equals weight.
    EXPECT_LT(dynamics.com_acceleration_ned_m_s2(state, hover, Disturbance{}).norm(), 1e-12);
  }
}

TEST(RigidBodyDynamics, WithAComOffsetTheCentreOfMassStillFallsFreelyWhileTheBodyTumbles) {
  // Checks the origin <-> CoM kinematics: p_c = p_o + R c must follow g exactly even though
  // the origin swings around it.
  RigidBodyParams p = tumbling_body();
  p.gravity_ned_m_s2 = Eigen::Vector3d(0.0, 0.0, kG);
  p.com_offset_frd_m = Eigen::Vector3d(0.03, -0.02, 0.05);
  const RigidBodyDynamics dynamics(p);
  RigidBodyState state = spinning({2.0, -1.0, 3.0});
  state.velocity_ned_m_s = Eigen::Vector3d(1.0, 0.5, -2.0);
  const auto com_of = [&](const RigidBodyState& s) {
    return Eigen::Vector3d(s.position_ned_m + s.attitude * p.com_offset_frd_m);
  };
  const Eigen::Vector3d com_start = com_of(state);
  const Eigen::Vector3d com_velocity =
      state.velocity_ned_m_s +
      state.attitude * state.angular_velocity_frd_rad_s.cross(p.com_offset_frd_m);
  double worst_m = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    dynamics.step(state, Wrench{}, Disturbance{}, 1e-3);
    const double t = k * 1e-3;
    const Eigen::Vector3d expected =
        com_start + com_velocity * t + 0.5 * p.gravity_ned_m_s2 * t * t;
    worst_m = std::max(worst_m, (com_of(state) - expected).norm());
  }
  EXPECT_LT(worst_m, 1e-9);
  RecordProperty("worst_com_error_m", testing::figure(worst_m));
}

TEST(RigidBodyDynamics, TranslationalDragActsInBodyAxes) {
  // Yawed 90 degrees, a northward world velocity is along body -y, so A_T's y entry applies:
  // v(t) = exp(-a_y t / m).
  RigidBodyParams p;
  p.mass_kg = 2.0;
  p.drag_translational = Eigen::Vector3d(0.5, 0.1, 0.0).asDiagonal();
  p.gravity_ned_m_s2.setZero();
  const RigidBodyDynamics dynamics(p);
  RigidBodyState state;
  state.attitude = Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ());
  state.velocity_ned_m_s = Eigen::Vector3d(1.0, 0.0, 0.0);
  state = integrate(dynamics, state, 1e-3, 2.0);
  EXPECT_NEAR(state.velocity_ned_m_s.x(), std::exp(-0.1 * 2.0 / 2.0), 1e-12);
  EXPECT_NEAR(state.velocity_ned_m_s.y(), 0.0, 1e-12);
}

TEST(RigidBodyDynamics, RotationalDragAndDisturbancesEnter) {
  RigidBodyParams p;
  p.inertia_kg_m2 = Eigen::Vector3d(0.02, 0.02, 0.04).asDiagonal();
  p.drag_rotational = Eigen::Vector3d(0.004, 0.004, 0.006).asDiagonal();
  const RigidBodyDynamics dynamics(p);
  RigidBodyState state;
  state.angular_velocity_frd_rad_s = Eigen::Vector3d(0.0, 0.0, 1.0);
  const Disturbance push{Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.01, 0.0)};
  const RigidBodyAccelerations a = dynamics.accelerations(state, Wrench{}, push);
  EXPECT_NEAR(a.angular_frd_rad_s2.z(), -0.006 / 0.04, 1e-12);
  EXPECT_NEAR(a.angular_frd_rad_s2.y(), 0.01 / 0.02, 1e-12);
  EXPECT_NEAR(a.linear_ned_m_s2.x(), 2.0 / p.mass_kg, 1e-12);
  EXPECT_NEAR(a.linear_ned_m_s2.z(), kG, 1e-12);
}

}  // namespace
}  // namespace omni::model
