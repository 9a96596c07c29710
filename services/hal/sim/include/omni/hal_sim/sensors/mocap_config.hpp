#pragma once

// Settings of the emulated OptiTrack. Defaults are DESIGN §6's: 120 Hz, 5.5 ms system latency
// (mid-exposure to transmit in the Motive 2.1 capture), position sigma 0.5 mm, attitude sigma
// 0.1 deg, and no dropouts or outliers until asked for.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace omni::hal_sim {

// Frames that can wait for delivery at once: latency_s * rate_hz must stay below this minus 2
// (one frame just sampled, one the caller has not popped yet).
inline constexpr std::size_t kMocapMaxFramesInFlight = 32;

// What a lost frame looks like downstream.
enum class MocapDropoutMode : std::uint8_t {
  // Nothing is delivered: a ROS 2 mocap driver, or Motive once the rigid body is gone, simply
  // stops sending. The default, because it is the case a consumer must catch on its own
  // (staleness by stamps), and it is what a silent camera link looks like too.
  kNotDelivered,
  // A frame is delivered with tracking_valid = false, as NatNet does by clearing the rigid
  // body's tracking-valid bit; its pose repeats the last valid pose delivered (identity at the
  // origin before any) and its mean_error_m is 0. The consumer must not use the pose.
  kDeliveredInvalid,
};

// Frames stamped in [t0_s, t1_s) are lost.
struct MocapDropoutWindow {
  double t0_s = 0.0;
  double t1_s = 0.0;
};

struct MocapConfig {
  double rate_hz = 120.0;
  double latency_s = 0.0055;                                   // delivered at stamp + latency
  double position_sigma_m = 0.0005;                            // white, per NED axis
  double attitude_sigma_rad = 0.1 * std::numbers::pi / 180.0;  // per body axis, rotation vector
  double mean_error_m = 0.0005;  // Motive's mean marker residual, reported on every valid frame

  // Random dropouts. On each frame outside a gap, a gap starts with dropout_probability; it
  // lasts a uniform whole number of frames in [dropout_gap_min_frames, dropout_gap_max_frames]
  // including that frame. The long-run lost fraction is p L / (1 - p + p L), L the mean gap
  // length (just p for gaps of one frame).
  double dropout_probability = 0.0;
  std::uint32_t dropout_gap_min_frames = 1;
  std::uint32_t dropout_gap_max_frames = 1;
  // Scheduled outages, by stamp time (may overlap; combine with the random ones).
  std::vector<MocapDropoutWindow> scheduled_dropouts;
  MocapDropoutMode dropout_mode = MocapDropoutMode::kNotDelivered;

  // Outliers (a mislabelled or swapped marker set): with outlier_probability per frame, that one
  // frame's position jumps by exactly outlier_position_m in a uniformly random direction and its
  // attitude turns by exactly outlier_attitude_rad about a uniformly random axis, on top of the
  // ordinary noise. tracking_valid stays true and mean_error_m does not rise: a wrong labelling
  // can fit the markers well, so only the consumer's gating can catch it.
  double outlier_probability = 0.0;
  double outlier_position_m = 0.05;
  double outlier_attitude_rad = 5.0 * std::numbers::pi / 180.0;

  std::uint64_t seed = 1;
};

// Empty when the config is usable; otherwise one line that starts with the offending field's
// path, e.g. "scheduled_dropouts[1]: t0_s must be < t1_s (got 3 >= 2)".
std::string validate(const MocapConfig& config);

}  // namespace omni::hal_sim
