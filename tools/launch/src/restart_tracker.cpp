#include "omni/launch/restart_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>

namespace omni::launch {

bool ExitStatus::stopped_late() const {
  return has_stop_deadline && signal == 0 && code == kStoppedLateExitCode;
}

bool ExitStatus::stopped_by_signal() const {
  return signal == SIGTERM || signal == SIGINT || signal == SIGHUP;
}

std::optional<double> RestartTracker::on_exit(ExitStatus status, double ran_for_s) {
  const bool wanted =
      policy_ == RestartPolicy::kAlways ||
      (policy_ == RestartPolicy::kOnFailure && status.failed() && !status.asked_to_stop());
  if (!wanted) return std::nullopt;
  if (max_restarts_ >= 0 && restarts_ >= max_restarts_) {
    limit_reached_ = true;
    return std::nullopt;
  }
  // A crash loop backs off; a crash after a long stable run is a fresh start.
  if (ran_for_s >= backoff_.reset_after_s) consecutive_ = 0;
  const double delay =
      std::min(backoff_.max_s, backoff_.initial_s * std::pow(2.0, std::min(consecutive_, 30)));
  ++consecutive_;
  ++restarts_;
  return delay;
}

}  // namespace omni::launch
