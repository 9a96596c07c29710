// The velocity loop's D term against the trajectory's feedforward: a vehicle that follows the
// reference must be given the reference's acceleration in full, and a setpoint step must not kick.
#include <gtest/gtest.h>

#include "omni/controller/position_control.hpp"

namespace omni::controller {
namespace {

constexpr double kDt = 0.001;

TEST(PositionControl, AVehicleOnTheReferenceRampGetsTheWholeFeedforwardAcceleration) {
  const ControllerConfig c;
  ASSERT_GT(c.vel_xy_d, 0.0) << "the case needs a D term to mean anything";
  PositionControl pc;
  const double a = 2.0;  // the square's corner ramp
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * kDt;
    Reference ref;
    ref.position_ned_m = Eigen::Vector3d(0.5 * a * t * t, 0.0, 0.0);
    ref.velocity_ned_m_s = Eigen::Vector3d(a * t, 0.0, 0.0);
    ref.acceleration_ned_m_s2 = Eigen::Vector3d(a, 0.0, 0.0);
    Estimate est;  // exactly on the reference
    est.position_ned_m = ref.position_ned_m;
    est.velocity_ned_m_s = ref.velocity_ned_m_s;
    acc = pc.update(c, ref, est, kDt, 10.0, Eigen::Vector3d::Zero());
  }
  // PX4's -kd * vel_dot would give a * (1 - kd) = 1.6 here.
  EXPECT_NEAR(acc.x(), a, 1e-3);
  EXPECT_NEAR(acc.y(), 0.0, 1e-9);
  EXPECT_NEAR(pc.integrator().x(), 0.0, 1e-9) << "no error, nothing to integrate";
}

TEST(PositionControl, APositionSetpointStepDoesNotKickTheDTerm) {
  const ControllerConfig c;
  PositionControl pc;
  Reference ref;
  ref.acceleration_ned_m_s2.setZero();
  const Estimate est;  // hovering at the origin
  pc.update(c, ref, est, kDt, 10.0, Eigen::Vector3d::Zero());
  ref.position_ned_m = Eigen::Vector3d(0.1, 0.0, 0.0);
  const Eigen::Vector3d acc = pc.update(c, ref, est, kDt, 10.0, Eigen::Vector3d::Zero());
  const double p_only = c.vel_xy_p * c.pos_xy_p * 0.1;
  EXPECT_NEAR(acc.x(), p_only, 0.01 * p_only) << "P only, plus one step of I";
}

}  // namespace
}  // namespace omni::controller
