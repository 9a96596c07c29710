// Step responses of the cascade on lib/model's rigid body (ideal allocator),
// with deploy/controllers/x500-gimbal.yaml: PX4's default gains (position P
// 0.95/1.0, velocity PID 1.8/0.4/0.2 and 4/2/0) and a stiffer yaw rate loop.
// Bounds: a 1 m step settles to 5 cm within 6 s with less than 15 cm
// overshoot; a 30 degree yaw step settles to 2 degrees within 4 s with less
// than 5 degrees overshoot.
#include <gtest/gtest.h>

#include <cmath>

#include "closed_loop.hpp"
#include "omni/msg/trajectory_setpoint.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::controller::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

Reference hover_at(const Eigen::Vector3d& p) {
  Reference r;
  r.position_ned_m = p;
  return r;
}

TEST(ClosedLoopStep, OmniLateralStepStaysLevel) {
  ClosedLoop loop(x500());
  const auto t = loop.run(
      hover_at({1.0, 0.0, -1.5}), 8.0, msg::CONTROL_MODE_OMNI,
      [](const auto& s) { return 1.0 - s.position_ned_m.x(); }, 0.05);
  EXPECT_LE(t.max_tilt_rad, 0.5 * kDeg);
  EXPECT_LT(t.max_overshoot_m, 0.15);
  EXPECT_GE(t.settle_time_s, 0.5) << "a 1 m step cannot settle at once";
  EXPECT_LT(t.settle_time_s, 6.0);
  EXPECT_NEAR(t.final.position_ned_m.z(), -1.5, 0.02);
  EXPECT_NEAR(t.final.position_ned_m.y(), 0.0, 0.02);
}

TEST(ClosedLoopStep, OmniLateralStepInYStaysLevel) {
  ClosedLoop loop(x500());
  const auto t = loop.run(
      hover_at({0.0, 1.0, -1.5}), 8.0, msg::CONTROL_MODE_OMNI,
      [](const auto& s) { return 1.0 - s.position_ned_m.y(); }, 0.05);
  EXPECT_LE(t.max_tilt_rad, 0.5 * kDeg);
  EXPECT_LT(t.max_overshoot_m, 0.15);
  EXPECT_LT(t.settle_time_s, 6.0);
}

TEST(ClosedLoopStep, ConventionalLateralStepTilts) {
  ClosedLoop loop(x500());
  const auto t = loop.run(
      hover_at({1.0, 0.0, -1.5}), 8.0, msg::CONTROL_MODE_CONVENTIONAL,
      [](const auto& s) { return 1.0 - s.position_ned_m.x(); }, 0.05);
  EXPECT_GT(t.max_tilt_rad, 3.0 * kDeg) << "collective thrust only: it must tilt to move";
  EXPECT_LT(t.max_tilt_rad, loop.config.tilt_max_rad);
  EXPECT_LT(t.max_overshoot_m, 0.15);
  EXPECT_LT(t.settle_time_s, 6.0);
}

TEST(ClosedLoopStep, ConventionalWrenchHasNoLateralForce) {
  ClosedLoop loop(x500());
  loop.run(
      hover_at({1.0, 0.0, -1.5}), 0.3, msg::CONTROL_MODE_CONVENTIONAL,
      [](const auto&) { return 0.0; }, 1.0);
  const auto& f = loop.cascade.output().wrench.force_frd_n;
  EXPECT_EQ(f.x(), 0.0);
  EXPECT_EQ(f.y(), 0.0);
  EXPECT_LT(f.z(), 0.0);
}

TEST(ClosedLoopStep, VerticalStepSettles) {
  for (const auto mode : {msg::CONTROL_MODE_OMNI, msg::CONTROL_MODE_CONVENTIONAL}) {
    ClosedLoop loop(x500());
    const auto t = loop.run(
        hover_at({0.0, 0.0, -2.5}), 8.0, mode,
        [](const auto& s) { return s.position_ned_m.z() + 2.5; }, 0.05);
    EXPECT_LT(t.max_overshoot_m, 0.15) << int(mode);
    EXPECT_GE(t.settle_time_s, 0.5);
    EXPECT_LT(t.settle_time_s, 6.0) << int(mode);
  }
}

TEST(ClosedLoopStep, YawStepSettles) {
  for (const auto mode : {msg::CONTROL_MODE_OMNI, msg::CONTROL_MODE_CONVENTIONAL}) {
    ClosedLoop loop(x500());
    Reference r = hover_at({0.0, 0.0, -1.5});
    r.yaw_rad = 30.0 * kDeg;
    const auto t = loop.run(
        r, 6.0, mode, [](const auto& s) { return 30.0 * kDeg - yaw_of(s.attitude); }, 2.0 * kDeg);
    EXPECT_LT(t.max_overshoot_m, 5.0 * kDeg) << int(mode);
    EXPECT_LT(t.settle_time_s, 4.0) << int(mode);
    EXPECT_NEAR(t.final.position_ned_m.norm(), 1.5, 0.02);
  }
}

TEST(ClosedLoopStep, PlainPx4YawGainsOvershootOnThisVehicle) {
  // Why the deployed file departs from PX4 on yaw (see its comment).
  ClosedLoop loop(x500());
  loop.config = ControllerConfig{};
  Reference r = hover_at({0.0, 0.0, -1.5});
  r.yaw_rad = 30.0 * kDeg;
  const auto t = loop.run(
      r, 6.0, msg::CONTROL_MODE_OMNI,
      [](const auto& s) { return 30.0 * kDeg - yaw_of(s.attitude); }, 2.0 * kDeg);
  EXPECT_GT(t.max_overshoot_m, 5.0 * kDeg);
}

TEST(ClosedLoopStep, HoverNeedsTheVehiclesWeightFromItsFile) {
  ClosedLoop loop(x500());
  loop.run(
      hover_at({0.0, 0.0, -1.5}), 2.0, msg::CONTROL_MODE_OMNI, [](const auto&) { return 0.0; },
      1.0);
  const auto v = x500();
  EXPECT_NEAR(-loop.cascade.output().wrench.force_frd_n.z(), v.mass_kg * 9.80665, 1e-3);
  EXPECT_NEAR(loop.state.position_ned_m.z(), -1.5, 1e-3);
}

TEST(ClosedLoopStep, OmniMinTiltTiltsOnlyBeyondTheLevelEnvelope) {
  ClosedLoop loop(x500());
  loop.config.omni_accel_xy_max_m_s2 = 0.5;
  loop.config.vel_xy_max_m_s = 5.0;
  Reference r = hover_at({3.0, 0.0, -1.5});
  r.attitude_mode = msg::ATTITUDE_MIN_TILT;
  const auto t = loop.run(
      r, 8.0, msg::CONTROL_MODE_OMNI, [](const auto& s) { return 3.0 - s.position_ned_m.x(); },
      0.05);
  EXPECT_GT(t.max_tilt_rad, 1.0 * kDeg) << "demand beyond 0.5 m/s^2 must come from tilting";
  Reference small = hover_at({loop.state.position_ned_m.x() + 0.1, 0.0, -1.5});
  small.attitude_mode = msg::ATTITUDE_MIN_TILT;
  const auto t2 = loop.run(
      small, 3.0, msg::CONTROL_MODE_OMNI, [](const auto&) { return 0.0; }, 1.0);
  EXPECT_LT(tilt_of(t2.final.attitude), 0.2 * kDeg) << "within the envelope it flies level";
}

TEST(ClosedLoopStep, OmniFixedAttitudeIsHeldWhileHovering) {
  ClosedLoop loop(x500());
  Reference r = hover_at({0.0, 0.0, -1.5});
  r.attitude_mode = msg::ATTITUDE_FIXED;
  r.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitX()));
  const auto t = loop.run(
      r, 5.0, msg::CONTROL_MODE_OMNI, [](const auto& s) { return s.position_ned_m.norm() - 1.5; },
      0.05);
  EXPECT_NEAR(tilt_of(t.final.attitude), 10.0 * kDeg, 0.2 * kDeg);
  EXPECT_LT(t.settle_time_s, 3.0);
}

}  // namespace
}  // namespace omni::controller::test
