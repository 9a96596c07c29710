#include "omni/hal_sim/sensors/mocap_config.hpp"

#include <cmath>
#include <numbers>

#include "config_checks.hpp"
#include "omni/msg/mocap_pose_check.hpp"

namespace omni::hal_sim {

namespace {

std::string check_latency(const MocapConfig& config) {
  // Frames in flight: about latency * rate, plus the one just taken and one not yet popped.
  const double frames_waiting = config.latency_s * config.rate_hz;
  const double limit = static_cast<double>(kMocapMaxFramesInFlight - 2);
  if (frames_waiting < limit) return {};
  return config_checks::format(
      "latency_s: must be shorter than %g frame periods at rate_hz %g, the frames the delivery "
      "queue can hold (got %g s)",
      limit, config.rate_hz, config.latency_s);
}

std::string check_gap_lengths(const MocapConfig& config) {
  if (config.dropout_gap_min_frames < 1) {
    return config_checks::format("dropout_gap_min_frames: must be >= 1 (got %u)",
                                 config.dropout_gap_min_frames);
  }
  if (config.dropout_gap_max_frames < config.dropout_gap_min_frames) {
    return config_checks::format(
        "dropout_gap_max_frames: must be >= dropout_gap_min_frames %u (got %u)",
        config.dropout_gap_min_frames, config.dropout_gap_max_frames);
  }
  return {};
}

std::string check_windows(const MocapConfig& config) {
  for (std::size_t i = 0; i < config.scheduled_dropouts.size(); ++i) {
    const MocapDropoutWindow& window = config.scheduled_dropouts[i];
    if (!std::isfinite(window.t0_s) || !std::isfinite(window.t1_s)) {
      return config_checks::format(
          "scheduled_dropouts[%zu]: t0_s and t1_s must be finite (got %g, %g)", i, window.t0_s,
          window.t1_s);
    }
    if (!(window.t0_s < window.t1_s)) {
      return config_checks::format("scheduled_dropouts[%zu]: t0_s must be < t1_s (got %g >= %g)", i,
                                   window.t0_s, window.t1_s);
    }
  }
  return {};
}

// What the graph's estimator takes (msg::mocap_pose_fault): beyond it every pose would be refused.
std::string check_mean_error(double value) {
  if (value >= 0.0 && value <= msg::MocapPoseLimits::kMaxMeanError_m) return {};
  return config_checks::format("mean_error_m: must be in [0, %g] m (got %g)",
                               msg::MocapPoseLimits::kMaxMeanError_m, value);
}

std::string check_outlier_attitude(double value) {
  if (value >= 0.0 && value <= std::numbers::pi) return {};
  return config_checks::format("outlier_attitude_rad: must be in [0, pi] (got %g)", value);
}

}  // namespace

std::string validate(const MocapConfig& config) {
  using namespace config_checks;
  // rate_hz first: the latency limit is counted in frame periods.
  std::string error = finite_positive("rate_hz", config.rate_hz);
  if (!error.empty()) return error;
  return first_error({
      finite_non_negative("latency_s", config.latency_s),
      check_latency(config),
      finite_non_negative("position_sigma_m", config.position_sigma_m),
      finite_non_negative("attitude_sigma_rad", config.attitude_sigma_rad),
      check_mean_error(config.mean_error_m),
      probability("dropout_probability", config.dropout_probability),
      check_gap_lengths(config),
      check_windows(config),
      probability("outlier_probability", config.outlier_probability),
      finite_non_negative("outlier_position_m", config.outlier_position_m),
      check_outlier_attitude(config.outlier_attitude_rad),
  });
}

}  // namespace omni::hal_sim
