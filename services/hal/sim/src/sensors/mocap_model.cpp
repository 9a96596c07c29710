#include "omni/hal_sim/sensors/mocap_model.hpp"

#include <stdexcept>
#include <utility>

namespace omni::hal_sim {

namespace {

// Fixed ids, one per random process; changing one changes every run's numbers.
enum MocapStream : std::uint64_t {
  kPositionNoise = 0x200,
  kAttitudeNoise = 0x201,
  kDropoutEvents = 0x202,
  kGapLengths = 0x203,
  kOutliers = 0x204,
};

// A pose due this close to now is delivered now: stamp + latency and the caller's step times
// are both rounded sums.
constexpr double kDeliveryTolerance_s = 1e-9;

MocapConfig checked(MocapConfig config) {
  const std::string error = validate(config);
  if (!error.empty()) throw std::invalid_argument(error);
  return config;
}

Eigen::Quaterniond exp_rotation_vector(const Eigen::Vector3d& rotation_vector_rad) {
  const double angle_rad = rotation_vector_rad.norm();
  if (angle_rad == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, rotation_vector_rad / angle_rad));
}

// A uniformly distributed direction: an isotropic normal vector, normalised.
Eigen::Vector3d random_unit_vector(RandomStream& stream) {
  Eigen::Vector3d v = stream.normal3();
  const double norm = v.norm();
  return norm > 0.0 ? Eigen::Vector3d(v / norm) : Eigen::Vector3d::UnitX();
}

}  // namespace

MocapModel::MocapModel(MocapConfig config)
    : config_(checked(std::move(config))),
      clock_(config_.rate_hz),
      position_noise_(config_.seed, kPositionNoise),
      attitude_noise_(config_.seed, kAttitudeNoise),
      dropout_events_(config_.seed, kDropoutEvents),
      gap_lengths_(config_.seed, kGapLengths),
      outliers_(config_.seed, kOutliers) {}

bool MocapModel::lost_at_random() {
  if (gap_frames_left_ > 0) {
    --gap_frames_left_;
    return true;
  }
  if (config_.dropout_probability == 0.0) return false;
  if (dropout_events_.uniform01() >= config_.dropout_probability) return false;
  const std::uint32_t gap_frames =
      gap_lengths_.uniform_int(config_.dropout_gap_min_frames, config_.dropout_gap_max_frames);
  gap_frames_left_ = gap_frames - 1;  // this frame is the gap's first
  return true;
}

bool MocapModel::in_scheduled_window(double stamp_s) const {
  for (const MocapDropoutWindow& window : config_.scheduled_dropouts) {
    if (stamp_s >= window.t0_s && stamp_s < window.t1_s) return true;
  }
  return false;
}

void MocapModel::sample(const TruthSample& truth) {
  std::int64_t slot = 0;
  if (!clock_.due(truth.t_s, slot)) return;
  ++frames_exposed_;

  MocapFrame frame;
  frame.stamp_s = truth.t_s;
  frame.delivery_s = truth.t_s + config_.latency_s;
  frame.seq = static_cast<std::uint64_t>(slot) + 1;

  // The noise and outlier streams draw on every frame, lost or not, so what frame k gets from
  // them does not depend on the dropout settings.
  const Eigen::Vector3d position_noise_ned_m = config_.position_sigma_m * position_noise_.normal3();
  const Eigen::Vector3d attitude_noise_frd_rad =
      config_.attitude_sigma_rad * attitude_noise_.normal3();
  const bool outlier =
      config_.outlier_probability > 0.0 && outliers_.uniform01() < config_.outlier_probability;
  Eigen::Vector3d outlier_jump_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d outlier_turn_frd_rad = Eigen::Vector3d::Zero();
  if (outlier) {
    outlier_jump_ned_m = config_.outlier_position_m * random_unit_vector(outliers_);
    outlier_turn_frd_rad = config_.outlier_attitude_rad * random_unit_vector(outliers_);
  }
  // Evaluated apart from the window test, so the gap process advances inside windows too.
  const bool lost_randomly = lost_at_random();
  const bool lost = in_scheduled_window(frame.stamp_s) || lost_randomly;

  if (lost) {
    ++frames_lost_;
    if (config_.dropout_mode == MocapDropoutMode::kNotDelivered) return;
    frame.position_ned_m = last_valid_position_ned_m_;
    frame.attitude = last_valid_attitude_;
    frame.tracking_valid = false;
    frame.mean_error_m = 0.0;
  } else {
    frame.position_ned_m = truth.position_ned_m + position_noise_ned_m + outlier_jump_ned_m;
    frame.attitude = truth.attitude * exp_rotation_vector(attitude_noise_frd_rad) *
                     exp_rotation_vector(outlier_turn_frd_rad);
    frame.attitude.normalize();
    frame.tracking_valid = true;
    frame.mean_error_m = config_.mean_error_m;
    frame.injected_outlier = outlier;
    last_valid_position_ned_m_ = frame.position_ned_m;
    last_valid_attitude_ = frame.attitude;
  }
  if (!pending_.push(frame)) ++frames_evicted_;
}

bool MocapModel::pop_ready(double now_s, MocapFrame& out) {
  if (pending_.empty()) return false;
  if (pending_.front().delivery_s > now_s + kDeliveryTolerance_s) return false;
  out = pending_.front();
  pending_.pop();
  return true;
}

}  // namespace omni::hal_sim
