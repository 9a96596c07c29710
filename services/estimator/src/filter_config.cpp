#include "omni/estimator/filter_config.hpp"

#include <cmath>
#include <sstream>

namespace omni::estimator {
namespace {

// "field: must be finite and > 0 (got x)" when v is not; empty otherwise.
std::string positive(const char* field, double v) {
  if (std::isfinite(v) && v > 0.0) return {};
  std::ostringstream os;
  os << field << ": must be finite and > 0 (got " << v << ")";
  return os.str();
}

}  // namespace

std::string validate(const FilterConfig& c) {
  const std::pair<const char*, double> positives[] = {
      {"filter.imu.gyro_noise_density_rad_s_sqrt_hz", c.imu.gyro_noise_density_rad_s_sqrt_hz},
      {"filter.imu.gyro_bias_walk_rad_s2_sqrt_hz", c.imu.gyro_bias_walk_rad_s2_sqrt_hz},
      {"filter.imu.accel_noise_density_m_s2_sqrt_hz", c.imu.accel_noise_density_m_s2_sqrt_hz},
      {"filter.imu.accel_bias_walk_m_s3_sqrt_hz", c.imu.accel_bias_walk_m_s3_sqrt_hz},
      {"filter.mocap.position_sigma_m", c.mocap.position_sigma_m},
      {"filter.mocap.attitude_sigma_rad", c.mocap.attitude_sigma_rad},
      {"filter.initial.position_m", c.initial.position_m},
      {"filter.initial.velocity_m_s", c.initial.velocity_m_s},
      {"filter.initial.attitude_rad", c.initial.attitude_rad},
      {"filter.initial.gyro_bias_rad_s", c.initial.gyro_bias_rad_s},
      {"filter.initial.accel_bias_m_s2", c.initial.accel_bias_m_s2},
      {"filter.gate_nis", c.gate_nis},
      {"filter.degraded_after_s", c.degraded_after_s},
      {"filter.lost_after_s", c.lost_after_s},
      {"filter.init_agreement_m", c.init_agreement_m},
      {"filter.init_agreement_rad", c.init_agreement_rad},
      {"filter.reset_agreement_m", c.reset_agreement_m},
      {"filter.max_imu_gap_s", c.max_imu_gap_s},
  };
  for (const auto& [field, v] : positives) {
    if (std::string problem = positive(field, v); !problem.empty()) return problem;
  }
  std::ostringstream os;
  if (c.lost_after_s <= c.degraded_after_s) {
    os << "filter.lost_after_s: must be > degraded_after_s (got " << c.lost_after_s
       << " <= " << c.degraded_after_s << ")";
  } else if (c.history_length < 2 || c.history_length > 100000) {
    os << "filter.history_length: must be in [2, 100000] (got " << c.history_length << ")";
  } else if (c.pending_poses < 1 || c.pending_poses > 10000) {
    os << "filter.pending_poses: must be in [1, 10000] (got " << c.pending_poses << ")";
  } else if (c.init_poses < 1) {
    os << "filter.init_poses: must be >= 1 (got " << c.init_poses << ")";
  } else if (c.reset_after_rejections < 1) {
    os << "filter.reset_after_rejections: must be >= 1 (got " << c.reset_after_rejections << ")";
  }
  return os.str();
}

}  // namespace omni::estimator
