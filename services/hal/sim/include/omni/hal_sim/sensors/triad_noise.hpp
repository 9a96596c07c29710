#pragma once

// Noise of one three-axis inertial sensor (gyro or accelerometer), each axis independent:
//   measured = truth + bias + white,  white ~ N(0, sigma^2), sigma = density * sqrt(rate)
//   bias(t + dt) = bias(t) + walk_density * sqrt(dt) * N(0, 1)
// i.e. the discrete form of white noise of the given spectral density seen through an
// anti-aliasing bandwidth of rate/2, plus a Wiener-process bias (the "rate random walk" term
// of an Allan plot).
//
// Limits: no scale-factor error, axis misalignment, g-sensitivity, temperature drift, bias
// instability (flicker) term, quantisation or saturation.

#include <Eigen/Core>

#include "omni/hal_sim/sensors/random_stream.hpp"

namespace omni::hal_sim {

class TriadNoise {
 public:
  TriadNoise(double white_sigma, double walk_density, const Eigen::Vector3d& initial_bias,
             RandomStream white_stream, RandomStream walk_stream);

  // Advances the bias random walk by dt_s.
  void walk(double dt_s);
  // truth + current bias + one draw of white noise.
  Eigen::Vector3d measure(const Eigen::Vector3d& truth);

  const Eigen::Vector3d& bias() const { return bias_; }

 private:
  double white_sigma_;
  double walk_density_;
  Eigen::Vector3d bias_;
  RandomStream white_stream_;
  RandomStream walk_stream_;
};

}  // namespace omni::hal_sim
