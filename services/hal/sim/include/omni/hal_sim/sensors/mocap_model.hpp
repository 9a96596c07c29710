#pragma once

// Emulated OptiTrack rigid body, the pose source hal-sim publishes as mocap_pose.
//
// Model, per camera frame on the rate grid (FrameClock):
//   position = p_true + n_p,            n_p ~ N(0, sigma_p^2 I)           (NED)
//   attitude = q_true * Exp(dtheta),    dtheta ~ N(0, sigma_a^2 I)       (body-frame rotation
//                                                                          vector)
// plus optional single-frame outlier jumps, random dropout gaps and scheduled outage windows
// (see MocapConfig for their exact laws and for how a lost frame shows). A frame taken at time
// t is stamped t (mid-exposure, as NatNet reports it) and delivered at t + latency through a
// preallocated queue, in order.
//
// Every effect draws from its own seeded stream (position noise, attitude noise, dropout
// events, gap lengths, outliers), and the noise and outlier streams draw on every frame, lost
// or not: the same seed gives the same frames bit for bit, switching dropouts on leaves the
// noise and outliers of the surviving frames unchanged, and switching outliers on leaves the
// other frames unchanged.
//
// Limits: noise is white (real mocap noise is slightly coloured and grows towards the edge of
// the capture volume); the latency is fixed, without network jitter; the rigid-body pivot is the
// FRD origin; exposure is instantaneous (no motion blur); the frame times are quantised to the
// caller's step (FrameClock).

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "omni/hal_sim/sensors/frame_clock.hpp"
#include "omni/hal_sim/sensors/mocap_config.hpp"
#include "omni/hal_sim/sensors/mocap_frame.hpp"
#include "omni/hal_sim/sensors/mocap_frame_ring.hpp"
#include "omni/hal_sim/sensors/random_stream.hpp"
#include "omni/hal_sim/sensors/truth_sample.hpp"

namespace omni::hal_sim {

class MocapModel {
 public:
  // Throws std::invalid_argument with validate()'s message when the config is unusable.
  explicit MocapModel(MocapConfig config);

  // Call at every physics step; takes a frame when one is due at truth.t_s.
  void sample(const TruthSample& truth);
  // Pops the oldest pending frame whose delivery time has come by now_s; false when none.
  // Call until it returns false to get every frame due.
  bool pop_ready(double now_s, MocapFrame& out);

  // Counters since construction.
  std::uint64_t frames_exposed() const { return frames_exposed_; }  // every frame taken
  std::uint64_t frames_lost() const { return frames_lost_; }        // random + scheduled dropouts
  std::uint64_t frames_evicted() const { return frames_evicted_; }  // queue overflow
  const MocapConfig& config() const { return config_; }

 private:
  bool lost_at_random();
  bool in_scheduled_window(double stamp_s) const;

  MocapConfig config_;
  FrameClock clock_;
  RandomStream position_noise_;
  RandomStream attitude_noise_;
  RandomStream dropout_events_;
  RandomStream gap_lengths_;
  RandomStream outliers_;
  std::uint32_t gap_frames_left_ = 0;
  MocapFrameRing pending_;
  Eigen::Vector3d last_valid_position_ned_m_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond last_valid_attitude_ = Eigen::Quaterniond::Identity();
  std::uint64_t frames_exposed_ = 0;
  std::uint64_t frames_lost_ = 0;
  std::uint64_t frames_evicted_ = 0;
};

}  // namespace omni::hal_sim
