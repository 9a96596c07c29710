// Actuator step responses: motor lag up vs down, servo rate limit and lag, range clamps,
// thrust saturation, and tilt thrust loss.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "omni/model/actuator_model.hpp"
#include "physics_test_support.hpp"

namespace omni::model {
namespace {

using testing::constant;
using testing::hexa;
using testing::x500;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kOneMinusInvE = 0.63212055882855767;  // 1 - 1/e

// Time at which `value(step)` first crosses `level`, linearly interpolated between samples.
template <typename Step>
double crossing_time(Step&& step_and_read, double start_value, double level, double dt,
                     int max_steps) {
  double previous = start_value;
  for (int k = 1; k <= max_steps; ++k) {
    const double value = step_and_read();
    if ((value - level) * (previous - level) <= 0.0 && value != previous) {
      return (k - 1 + (level - previous) / (value - previous)) * dt;
    }
    previous = value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double measured_motor_tau(double from_n, double to_n) {
  ActuatorModel model(x500());
  model.reset(constant(x500(), from_n), constant(x500(), 0.0));
  ActuatorCommand command(4);
  command.armed = true;
  command.thrust_n.setConstant(to_n);
  const double dt = 1e-4;
  return crossing_time(
      [&] {
        model.step(command, dt);
        return model.state().thrust_n[0];
      },
      from_n, from_n + kOneMinusInvE * (to_n - from_n), dt, 10000);
}

TEST(ActuatorModel, MotorLagIsFasterUpThanDown) {
  const double tau_up = measured_motor_tau(0.5, 13.0);
  const double tau_down = measured_motor_tau(13.0, 0.5);
  EXPECT_NEAR(tau_up, 0.0125, 1e-6);
  EXPECT_NEAR(tau_down, 0.025, 1e-6);
  RecordProperty("tau_up_s", testing::figure(tau_up));
  RecordProperty("tau_down_s", testing::figure(tau_down));
}

TEST(ActuatorModel, SpeedFollowsThrust) {
  ActuatorModel model(x500());
  model.reset(constant(x500(), 13.0), constant(x500(), 0.0));
  EXPECT_NEAR(model.state().speed_rad_s[2], std::sqrt(13.0 / 8.54858e-6), 1e-9);
}

TEST(ActuatorModel, FortyDegreeTiltStepTakesFortyDegreesOverTheRate) {
  ActuatorModel model(x500());
  model.reset(constant(x500(), 5.0), constant(x500(), 0.0));
  ActuatorCommand command(4);
  command.armed = true;
  command.thrust_n.setConstant(5.0);
  command.tilt_rad.setConstant(40.0 * kRadPerDeg);
  const double dt = 1e-4;
  const double expected_s = 40.0 * kRadPerDeg / 20.94;  // 33.34 ms
  int steps = 0;
  while (model.state().tilt_rad[0] < 40.0 * kRadPerDeg && steps < 10000) {
    model.step(command, dt);
    ++steps;
    if (model.state().tilt_rad[0] < 40.0 * kRadPerDeg) {
      ASSERT_NEAR(model.state().tilt_rate_rad_s[0], 20.94, 1e-9);
    }
  }
  EXPECT_NEAR(steps * dt, expected_s, dt);
  EXPECT_EQ(model.state().tilt_rad[0], 40.0 * kRadPerDeg);
  model.step(command, dt);
  EXPECT_EQ(model.state().tilt_rate_rad_s[0], 0.0);
  RecordProperty("slew_s", testing::figure(steps * dt));
}

TEST(ActuatorModel, TiltIsClampedToTheRange) {
  ActuatorModel model(x500());
  ActuatorCommand command(4);
  command.tilt_rad << 60.0 * kRadPerDeg, -70.0 * kRadPerDeg, 10.0 * kRadPerDeg,
      std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 1000; ++k) model.step(command, 1e-3);
  EXPECT_DOUBLE_EQ(model.state().tilt_rad[0], 40.0 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(model.state().tilt_rad[1], -40.0 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(model.state().tilt_rad[2], 10.0 * kRadPerDeg);
  EXPECT_EQ(model.state().tilt_rad[3], 0.0);  // a non-finite command holds the angle
}

TEST(ActuatorModel, ServoLagIsFirstOrderBelowTheRateLimit) {
  // Hexa servo: tau 20 ms, 12 rad/s. A 0.05 rad step starts at 2.5 rad/s, under the limit.
  ActuatorModel model(hexa());
  ActuatorCommand command(6);
  command.tilt_rad.setConstant(0.05);
  const double dt = 1e-4;
  const double tau = crossing_time(
      [&] {
        model.step(command, dt);
        return model.state().tilt_rad[0];
      },
      0.0, kOneMinusInvE * 0.05, dt, 10000);
  EXPECT_NEAR(tau, 0.02, 1e-6);
}

TEST(ActuatorModel, ServoLagIsRateLimitedForLargeSteps) {
  ActuatorModel model(hexa());
  ActuatorCommand command(6);
  command.tilt_rad.setConstant(0.5);  // would start at 25 rad/s
  model.step(command, 1e-3);
  EXPECT_NEAR(model.state().tilt_rate_rad_s[0], 12.0, 1e-9);
  for (int k = 0; k < 1000; ++k) model.step(command, 1e-3);
  EXPECT_NEAR(model.state().tilt_rad[0], 0.5, 1e-12);
}

TEST(ActuatorModel, ThrustSaturatesWhileRunningAndStopsWhenDisarmed) {
  ActuatorModel model(x500());
  ActuatorCommand command(4);
  command.armed = true;
  command.thrust_n << 20.0, 0.1, -3.0, std::numeric_limits<double>::quiet_NaN();
  double peak = 0.0;
  for (int k = 0; k < 1000; ++k) {
    model.step(command, 1e-3);
    peak = std::max(peak, model.state().thrust_n.maxCoeff());
  }
  EXPECT_LE(peak, 13.0);
  EXPECT_NEAR(model.state().thrust_n[0], 13.0, 1e-9);
  EXPECT_NEAR(model.state().thrust_n[1], 0.5, 1e-9);  // idle: a running motor cannot stop
  EXPECT_NEAR(model.state().thrust_n[2], 0.5, 1e-9);
  EXPECT_NEAR(model.state().thrust_n[3], 0.0, 1e-9);  // non-finite: treated as stopped
  command.armed = false;
  for (int k = 0; k < 1000; ++k) model.step(command, 1e-3);
  EXPECT_NEAR(model.state().thrust_n.maxCoeff(), 0.0, 1e-9);
  EXPECT_GE(model.state().thrust_n.minCoeff(), 0.0);
}

TEST(ActuatorModel, TiltThrustLossScalesThrustByOneMinusKTimesAbsTilt) {
  // Hexa file: 0.05 per rad.
  Eigen::VectorXd tilt(6);
  tilt << 0.3, -0.3, 0.0, 0.5, -0.5, 0.1;
  ActuatorModel with_loss(hexa());
  with_loss.reset(constant(hexa(), 10.0), tilt);
  ActuatorModel without_loss(hexa(), ActuatorModelOptions{false});
  without_loss.reset(constant(hexa(), 10.0), tilt);
  EXPECT_DOUBLE_EQ(with_loss.tilt_thrust_loss_per_rad(), 0.05);
  EXPECT_EQ(without_loss.tilt_thrust_loss_per_rad(), 0.0);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(with_loss.state().effective_thrust_n[i], 10.0 * (1.0 - 0.05 * std::abs(tilt[i])),
                1e-12);
    EXPECT_EQ(with_loss.state().thrust_n[i], 10.0);
    EXPECT_EQ(without_loss.state().effective_thrust_n[i], 10.0);
  }
}

TEST(ActuatorModel, RejectsBadInput) {
  ActuatorModel model(x500());
  EXPECT_THROW(model.step(ActuatorCommand(6), 1e-3), std::invalid_argument);
  EXPECT_THROW(model.step(ActuatorCommand(4), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace omni::model
