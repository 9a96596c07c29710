#ifndef OMNI_ESTIMATOR_NATNET_MOTIVE_FRAME_HPP
#define OMNI_ESTIMATOR_NATNET_MOTIVE_FRAME_HPP

// From Motive's coordinates and clock to the estimator's (DESIGN.md §2), done only here.
//
// Frames: Motive streams Y-up (its default) or Z-up, right-handed. Y-up becomes NED as
// N = +X, E = +Z, D = −Y; Z-up as N = +X, E = −Y, D = −Z. Both changes of basis have det +1,
// so the same matrix C also maps the rigid body's own axes (Motive's X, Y (up), Z become F, −D,
// R for Y-up) and the attitude is q_ned = (w, C v), of the norm Motive sent. An optional yaw
// offset turns the result about D, for a Motive ground plane whose X is not north.
//
// Time: NatNet 3+ stamps each frame with the camera mid-exposure and transmit times in ticks of
// the server's high-resolution clock. The pose is stamped at arrival − (transmit −
// mid-exposure) / clock − network transit, on the receiver's clock, i.e. at mid-exposure.

#include <cstdint>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/estimator/natnet/natnet_packets.hpp"

namespace omni::estimator::natnet {

enum class UpAxis : std::uint8_t { kY, kZ };

struct FrameConversion {
  UpAxis up = UpAxis::kY;
  double yaw_offset_rad = 0.0;
};

struct NedPose {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD -> NED, w >= 0
};

NedPose to_ned(const RigidBody& body, const FrameConversion& conversion);

// Seconds from camera mid-exposure to transmit; nullopt when the clock rate is unknown (0) or
// the stamps are out of order or implausible (over a second).
std::optional<double> system_latency_s(const Frame& frame, std::uint64_t clock_hz);

// The mid-exposure time on the receiver's clock, or nullopt as above.
std::optional<std::uint64_t> mid_exposure_stamp_ns(const Frame& frame, std::uint64_t clock_hz,
                                                   std::uint64_t arrival_ns,
                                                   std::uint64_t transit_ns);

}  // namespace omni::estimator::natnet

#endif  // OMNI_ESTIMATOR_NATNET_MOTIVE_FRAME_HPP
