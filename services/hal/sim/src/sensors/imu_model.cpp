#include "omni/hal_sim/sensors/imu_model.hpp"

#include <cmath>
#include <stdexcept>

#include "omni/model/physical_constants.hpp"

namespace omni::hal_sim {

namespace {

// Fixed ids, one per random process; changing one changes every run's numbers.
enum ImuStream : std::uint64_t {
  kGyroWhite = 0x100,
  kGyroWalk = 0x101,
  kAccelWhite = 0x102,
  kAccelWalk = 0x103,
};

const ImuConfig& checked(const ImuConfig& config) {
  const std::string error = validate(config);
  if (!error.empty()) throw std::invalid_argument(error);
  return config;
}

const Eigen::Vector3d kGravityNed_m_s2(0.0, 0.0, model::kStandardGravity_m_s2);

}  // namespace

ImuModel::ImuModel(const ImuConfig& config)
    : config_(checked(config)),
      clock_(config.rate_hz),
      gyro_(config.gyro.noise_density_rad_s_sqrt_hz * std::sqrt(config.rate_hz),
            config.gyro.bias_walk_rad_s2_sqrt_hz, config.gyro.initial_bias_frd_rad_s,
            RandomStream(config.seed, kGyroWhite), RandomStream(config.seed, kGyroWalk)),
      accel_(config.accel.noise_density_m_s2_sqrt_hz * std::sqrt(config.rate_hz),
             config.accel.bias_walk_m_s3_sqrt_hz, config.accel.initial_bias_frd_m_s2,
             RandomStream(config.seed, kAccelWhite), RandomStream(config.seed, kAccelWalk)) {}

bool ImuModel::sample(const TruthSample& truth, ImuSample& out) {
  std::int64_t slot = 0;
  if (!clock_.due(truth.t_s, slot)) return false;
  if (sampled_) {
    // Walk over the whole elapsed time, skipped slots included, so the bias statistics do not
    // depend on the caller's step.
    const double elapsed_s = static_cast<double>(slot - last_slot_) * clock_.period_s();
    gyro_.walk(elapsed_s);
    accel_.walk(elapsed_s);
  }
  last_slot_ = slot;
  sampled_ = true;

  const Eigen::Vector3d specific_force_frd_m_s2 =
      truth.attitude.conjugate() * (truth.acceleration_ned_m_s2 - kGravityNed_m_s2);
  out.stamp_s = truth.t_s;
  out.seq = static_cast<std::uint64_t>(slot) + 1;
  out.gyro_frd_rad_s = gyro_.measure(truth.angular_velocity_frd_rad_s);
  out.accel_frd_m_s2 = accel_.measure(specific_force_frd_m_s2);
  return true;
}

}  // namespace omni::hal_sim
