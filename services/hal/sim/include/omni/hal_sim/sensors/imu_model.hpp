#pragma once

// Simulated strapdown IMU at the body origin, sampled on its own rate grid (FrameClock):
//   gyro  = omega_frd + b_g + n_g
//   accel = R^T (a_ned - g_ned) + b_a + n_a,   g_ned = (0, 0, +9.80665)
// so a vehicle at rest and level reads (0, 0, -9.80665) and one in free fall reads 0. Noise and
// bias walk per TriadNoise; the first sample reads the initial bias exactly, and the bias walks
// by the elapsed slots' time before every later sample.
//
// Four independent random streams (gyro white, gyro walk, accel white, accel walk), all derived
// from config.seed: the same seed gives the same samples bit for bit.
//
// Limits: the sensor sits at the body origin (no lever-arm centripetal terms), perfectly aligned
// with FRD; no vibration, no coning/sculling or anti-aliasing filter dynamics (the truth is
// point-sampled), no delay; see TriadNoise for the noise model's own limits.

#include <cstdint>

#include <Eigen/Core>

#include "omni/hal_sim/sensors/frame_clock.hpp"
#include "omni/hal_sim/sensors/imu_config.hpp"
#include "omni/hal_sim/sensors/imu_sample.hpp"
#include "omni/hal_sim/sensors/triad_noise.hpp"
#include "omni/hal_sim/sensors/truth_sample.hpp"

namespace omni::hal_sim {

class ImuModel {
 public:
  // Throws std::invalid_argument with validate()'s message when the config is unusable.
  explicit ImuModel(const ImuConfig& config);

  // Call at every physics step; true (and `out` filled) when a sample is due at truth.t_s.
  bool sample(const TruthSample& truth, ImuSample& out);

  // The biases in the most recent sample (ground truth for logs and estimator tests).
  const Eigen::Vector3d& gyro_bias_frd_rad_s() const { return gyro_.bias(); }
  const Eigen::Vector3d& accel_bias_frd_m_s2() const { return accel_.bias(); }
  const ImuConfig& config() const { return config_; }

 private:
  ImuConfig config_;
  FrameClock clock_;
  TriadNoise gyro_;
  TriadNoise accel_;
  std::int64_t last_slot_ = 0;
  bool sampled_ = false;
};

}  // namespace omni::hal_sim
