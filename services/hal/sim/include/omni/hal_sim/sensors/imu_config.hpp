#pragma once

// Settings of the simulated IMU. Defaults are DESIGN §6's sim defaults (the RotorS ADIS16448
// figures, conservative for an ICM-42688) at the 1 kHz rate the pipeline runs on.

#include <cstdint>
#include <string>

#include <Eigen/Core>

namespace omni::hal_sim {

struct GyroConfig {
  double noise_density_rad_s_sqrt_hz = 3.4e-4;
  double bias_walk_rad_s2_sqrt_hz = 3.9e-5;
  Eigen::Vector3d initial_bias_frd_rad_s = Eigen::Vector3d::Zero();
};

struct AccelConfig {
  double noise_density_m_s2_sqrt_hz = 4e-3;
  double bias_walk_m_s3_sqrt_hz = 6e-3;
  Eigen::Vector3d initial_bias_frd_m_s2 = Eigen::Vector3d::Zero();
};

struct ImuConfig {
  double rate_hz = 1000.0;
  GyroConfig gyro;
  AccelConfig accel;
  std::uint64_t seed = 1;
};

// Empty when the config is usable; otherwise one line that starts with the offending field's
// path, e.g. "gyro.noise_density_rad_s_sqrt_hz: must be finite and >= 0 (got -1)".
std::string validate(const ImuConfig& config);

}  // namespace omni::hal_sim
