#include "omni/hal_sim/sensors/imu_config.hpp"

#include "config_checks.hpp"

namespace omni::hal_sim {

std::string validate(const ImuConfig& config) {
  using namespace config_checks;
  const GyroConfig& gyro = config.gyro;
  const AccelConfig& accel = config.accel;
  return first_error({
      finite_positive("rate_hz", config.rate_hz),
      finite_non_negative("gyro.noise_density_rad_s_sqrt_hz", gyro.noise_density_rad_s_sqrt_hz),
      finite_non_negative("gyro.bias_walk_rad_s2_sqrt_hz", gyro.bias_walk_rad_s2_sqrt_hz),
      finite_vector("gyro.initial_bias_frd_rad_s", gyro.initial_bias_frd_rad_s),
      finite_non_negative("accel.noise_density_m_s2_sqrt_hz", accel.noise_density_m_s2_sqrt_hz),
      finite_non_negative("accel.bias_walk_m_s3_sqrt_hz", accel.bias_walk_m_s3_sqrt_hz),
      finite_vector("accel.initial_bias_frd_m_s2", accel.initial_bias_frd_m_s2),
  });
}

}  // namespace omni::hal_sim
