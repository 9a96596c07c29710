#ifndef OMNI_LAUNCH_RESTART_TRACKER_HPP
#define OMNI_LAUNCH_RESTART_TRACKER_HPP

#include <optional>

#include "omni/launch/graph_spec.hpp"

namespace omni::launch {

// What a service exits with when its own stop deadline ended a stop asked of it
// (runtime::StopDeadline::kExitCode; main.cpp checks the two agree).
inline constexpr int kStoppedLateExitCode = 124;

// How a child ended: an exit code, or the signal that killed it.
struct ExitStatus {
  int code = 0;
  int signal = 0;
  // The child is an omnirotor service (it reports health), whose 124 is its stop deadline's.
  // Another program's 124 is its own (timeout(1)'s, a DDS agent's error).
  bool has_stop_deadline = true;
  bool failed() const { return code != 0 || signal != 0; }
  // Asked to stop (by anyone: an operator's SIGTERM), it stopped, late: its own stop deadline
  // ended it. Not restarted under on-failure, as a clean stop is not; still a failure to report.
  bool stopped_late() const;
  // Killed by a signal that asks a process to stop (SIGTERM, SIGINT, SIGHUP), which is how a
  // service ends that is asked before its handlers are in (its start-up), and how any other
  // program ends that has none: no failure, to restart or to report. systemd counts SIGPIPE so
  // too; here it is a failure (a service has no pipe to lose but its log, and that is an error).
  bool stopped_by_signal() const;
  // Asked to stop by anyone, and stopped: on-failure leaves it down.
  bool asked_to_stop() const { return stopped_late() || stopped_by_signal(); }
};

// Applies a service's restart policy and backoff to the ends of its runs.
class RestartTracker {
 public:
  RestartTracker() : RestartTracker(RestartPolicy::kNever, Backoff{}, 0) {}
  RestartTracker(RestartPolicy policy, Backoff backoff, int max_restarts)
      : policy_(policy), backoff_(backoff), max_restarts_(max_restarts) {}

  // The delay before the next start, or nullopt when the service stays down.
  std::optional<double> on_exit(ExitStatus status, double ran_for_s);
  // Restarts granted so far: what the next run learns as OMNI_RESTART_COUNT.
  int restarts() const { return restarts_; }
  bool limit_reached() const { return limit_reached_; }

 private:
  RestartPolicy policy_;
  Backoff backoff_;
  int max_restarts_;
  int restarts_ = 0;
  int consecutive_ = 0;
  bool limit_reached_ = false;
};

}  // namespace omni::launch

#endif
