#pragma once

// One emulated OptiTrack rigid-body frame, before it is put on the wire as omni::msg::MocapPose.

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace omni::hal_sim {

struct MocapFrame {
  double stamp_s = 0.0;     // mid-exposure time: the truth time the pose was taken at
  double delivery_s = 0.0;  // stamp_s + latency: when pop_ready starts returning it
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();      // of the body FRD origin
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD -> world NED
  bool tracking_valid = true;
  double mean_error_m = 0.0;
  // Camera frame number: grid slot + 1, so it counts lost frames too (like NatNet's frame
  // number) and a gap between delivered frames shows how many were lost. Never 0, which the
  // imu message reserves for "no mocap yet".
  std::uint64_t seq = 0;
  // Sim-only diagnostic, never put on the wire: this frame carries an injected outlier jump.
  bool injected_outlier = false;
};

}  // namespace omni::hal_sim
