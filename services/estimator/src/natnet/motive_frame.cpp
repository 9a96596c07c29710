#include "omni/estimator/natnet/motive_frame.hpp"

#include <cmath>

namespace omni::estimator::natnet {

NedPose to_ned(const RigidBody& body, const FrameConversion& conversion) {
  const Eigen::Vector3d p(body.position_m[0], body.position_m[1], body.position_m[2]);
  const Eigen::Vector3d v(body.orientation_xyzw[0], body.orientation_xyzw[1],
                          body.orientation_xyzw[2]);
  const double w = body.orientation_xyzw[3];
  Eigen::Matrix3d C;
  if (conversion.up == UpAxis::kY) {
    C << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  } else {
    C << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  }
  NedPose out;
  out.position_ned_m = C * p;
  const Eigen::Vector3d cv = C * v;
  // Not normalised: C and the yaw keep Motive's norm, so a corrupt quaternion (0.5, 0, 0, 0) is
  // refused by the estimator's norm check as any other source's is, not made a level attitude.
  out.attitude = Eigen::Quaterniond(w, cv.x(), cv.y(), cv.z());
  if (conversion.yaw_offset_rad != 0.0) {
    const Eigen::AngleAxisd yaw(conversion.yaw_offset_rad, Eigen::Vector3d::UnitZ());
    out.position_ned_m = yaw * out.position_ned_m;
    out.attitude = Eigen::Quaterniond(yaw) * out.attitude;
  }
  if (out.attitude.w() < 0.0) out.attitude.coeffs() = -out.attitude.coeffs();
  return out;
}

std::optional<double> system_latency_s(const Frame& frame, std::uint64_t clock_hz) {
  if (clock_hz == 0 || frame.transmit_ticks < frame.mid_exposure_ticks) return std::nullopt;
  const double s = static_cast<double>(frame.transmit_ticks - frame.mid_exposure_ticks) /
                   static_cast<double>(clock_hz);
  if (!(s <= 1.0)) return std::nullopt;
  return s;
}

std::optional<std::uint64_t> mid_exposure_stamp_ns(const Frame& frame, std::uint64_t clock_hz,
                                                   std::uint64_t arrival_ns,
                                                   std::uint64_t transit_ns) {
  const auto latency = system_latency_s(frame, clock_hz);
  if (!latency) return std::nullopt;
  const auto back = static_cast<std::uint64_t>(std::llround(*latency * 1e9)) + transit_ns;
  if (back > arrival_ns) return std::nullopt;
  return arrival_ns - back;
}

}  // namespace omni::estimator::natnet
