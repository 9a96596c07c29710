#pragma once

// A moving, turning truth trajectory and a loop that drives a MocapModel over it the way the
// physics loop will: sample() and then pop_ready() at every step.

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/hal_sim/sensors/mocap_model.hpp"

namespace omni::hal_sim::test {

inline TruthSample moving_truth(double t_s) {
  TruthSample truth;
  truth.t_s = t_s;
  truth.position_ned_m = Eigen::Vector3d(std::sin(t_s), std::cos(0.5 * t_s), -1.0 - 0.01 * t_s);
  truth.attitude =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * t_s, Eigen::Vector3d(1, 2, 3).normalized()) *
                         Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  return truth;
}

struct Delivery {
  MocapFrame frame;
  double popped_at_s = 0.0;
};

// Steps t = k * step_s over [0, duration_s), then drains whatever is still in flight.
inline std::vector<Delivery> run_mocap(MocapModel& mocap, double duration_s, double step_s) {
  std::vector<Delivery> out;
  out.reserve(static_cast<std::size_t>(duration_s * mocap.config().rate_hz) + 16);
  const auto steps = static_cast<long>(std::lround(duration_s / step_s));
  MocapFrame frame;
  for (long k = 0; k < steps; ++k) {
    const double t_s = static_cast<double>(k) * step_s;
    mocap.sample(moving_truth(t_s));
    while (mocap.pop_ready(t_s, frame)) out.push_back({frame, t_s});
  }
  const double end_s = duration_s + 10.0;
  while (mocap.pop_ready(end_s, frame)) out.push_back({frame, end_s});
  return out;
}

inline Eigen::Vector3d position_error_ned_m(const MocapFrame& frame) {
  return frame.position_ned_m - moving_truth(frame.stamp_s).position_ned_m;
}

// Rotation vector of truth^-1 * measured: the error in body axes.
inline Eigen::Vector3d attitude_error_frd_rad(const MocapFrame& frame) {
  Eigen::Quaterniond error = moving_truth(frame.stamp_s).attitude.conjugate() * frame.attitude;
  if (error.w() < 0.0) error.coeffs() = -error.coeffs();
  const Eigen::AngleAxisd angle_axis(error);
  return angle_axis.angle() * angle_axis.axis();
}

inline MocapConfig noiseless_mocap() {
  MocapConfig config;
  config.position_sigma_m = 0.0;
  config.attitude_sigma_rad = 0.0;
  return config;
}

}  // namespace omni::hal_sim::test
