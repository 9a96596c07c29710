#pragma once

// One IMU output, before it is put on the wire as omni::msg::Imu.

#include <cstdint>

#include <Eigen/Core>

namespace omni::hal_sim {

struct ImuSample {
  double stamp_s = 0.0;  // the truth time the sample was taken at
  // Grid slot of the sample plus one (FrameClock): consecutive at the configured rate, a jump
  // means the caller stepped over slots.
  std::uint64_t seq = 0;
  Eigen::Vector3d gyro_frd_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_frd_m_s2 = Eigen::Vector3d::Zero();  // specific force
};

}  // namespace omni::hal_sim
