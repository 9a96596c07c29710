#ifndef OMNI_ESTIMATOR_FILTER_CONFIG_HPP
#define OMNI_ESTIMATOR_FILTER_CONFIG_HPP

// Settings of the fusion filter. Noise defaults are DESIGN.md §6's sim defaults (the IMU's
// datasheet-style densities and the OptiTrack figures), so the filter is consistent with
// hal-sim out of the box; a real IMU wants its own densities here.

#include <cstddef>
#include <cstdint>
#include <string>

#include "omni/estimator/error_state_ekf.hpp"

namespace omni::estimator {

struct InitialSigmas {
  double position_m = 0.01;
  double velocity_m_s = 1.0;
  double attitude_rad = 0.035;  // 2°
  double gyro_bias_rad_s = 0.02;
  double accel_bias_m_s2 = 0.3;
};

struct FilterConfig {
  ImuNoise imu;
  PoseNoise mocap;
  InitialSigmas initial;

  // IMU samples of state kept for re-fusing late poses: the mocap latency the filter can
  // compensate is history_length / imu rate (256 ms at 1 kHz).
  std::size_t history_length = 256;
  // Poses waiting for the IMU to reach their stamp (or, in lockstep, for the imu that names
  // them).
  std::size_t pending_poses = 32;

  // NIS gate on the 6-dof pose innovation: χ²(6) is above 27.9 with probability 1e-4.
  double gate_nis = 30.0;
  // Data time since the last fused pose after which the estimate is DEGRADED, then LOST.
  double degraded_after_s = 0.05;
  double lost_after_s = 1.0;

  // Initialisation waits for this many consecutive valid poses that agree with each other.
  std::uint32_t init_poses = 3;
  double init_agreement_m = 0.05;
  double init_agreement_rad = 0.0873;  // 5°
  // A jump the gate keeps rejecting is taken as real (a re-placed rigid body, a moved origin)
  // after this many consecutive rejected poses that agree with each other; the filter then
  // re-anchors on them instead of coasting away.
  std::uint32_t reset_after_rejections = 12;
  double reset_agreement_m = 0.05;

  // A hole in the IMU stream longer than this cannot be bridged by dead reckoning: the filter
  // starts over.
  double max_imu_gap_s = 0.1;
};

// Empty when usable; otherwise one line starting with the offending field, e.g.
// "filter.gate_nis: must be finite and > 0 (got -1)".
std::string validate(const FilterConfig& config);

}  // namespace omni::estimator

#endif  // OMNI_ESTIMATOR_FILTER_CONFIG_HPP
