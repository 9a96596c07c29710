#ifndef OMNI_RUNTIME_STOP_DEADLINE_HPP
#define OMNI_RUNTIME_STOP_DEADLINE_HPP

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace omni::runtime {

// Bounds a service's stop. A supervisor that asks a service to stop (omni-launch, systemd)
// kills it after its own timeout, but a SIGTERM from anyone else, or a stop the service
// begins itself, has no such bound: a callback, a middleware teardown or an exit-time
// destructor that hangs would leave a process that said it was stopping running for ever,
// holding its DDS ports and its place in the graph. Once the stop begins (the shutdown fd
// becomes readable, or begin()), the process has `budget` to end; past it, `on_expiry` runs
// with what was said of the stop so far.
class StopDeadline {
 public:
  using Expiry = std::function<void(const std::string& why)>;
  // What a process ended by its deadline exits with when the stop was asked of it (the shutdown
  // fd; timeout(1)'s code): it was to stop, and did, late. omni-launch's on-failure policy leaves
  // it down, as it does a clean stop: an operator's SIGTERM to a HAL being swapped out, whose
  // middleware teardown then hung, had it restarted beside the HAL swapped in.
  static constexpr int kExitCode = 124;
  // A stop the process began itself (begin(): an unhandled error) that hung: a failure, restarted
  // under on-failure, as the error's own exit would have been.
  static constexpr int kOwnStopExitCode = 1;

  // `stop_fd` is watched for readability (bus::shutdown_fd() in a service); -1 watches
  // nothing and only begin() starts the clock. The default expiry writes the reason to
  // stderr and _exit()s (kExitCode or kOwnStopExitCode), and then the deadline also covers what
  // runs after this object is gone (static destructors, exit()): a stop begun by then is watched to
  // the process's end. A given expiry is never called after the destructor.
  StopDeadline(std::string who, std::chrono::milliseconds budget, int stop_fd,
               Expiry on_expiry = {});
  ~StopDeadline();
  StopDeadline(const StopDeadline&) = delete;
  StopDeadline& operator=(const StopDeadline&) = delete;

  // The stop has begun on the process's own account. Beginning again keeps the first clock.
  void begin();
  // Where the stop is, for the expiry's message ("tearing down the node").
  void phase(const char* what);

 private:
  struct State;
  static void watch(const std::shared_ptr<State>& s, int stop_fd);

  std::shared_ptr<State> state_;
  bool outlives_owner_ = false;
  std::thread watcher_;
};

// A service's stop budget from OMNI_STOP_TIMEOUT_S (nullptr: unset), the time its supervisor
// gives it before SIGKILL (omni-launch sets it from the graph's stop_timeout_s): four fifths of
// it, so that a hung stop is ended, and said, by the service itself; 4 s when unset (systemd's
// TimeoutStopSec=5). Throws std::invalid_argument naming the variable when the value is not a
// finite number of seconds in [0.1, 600].
std::chrono::milliseconds stop_budget_from_env(const char* stop_timeout_s);

}  // namespace omni::runtime

#endif  // OMNI_RUNTIME_STOP_DEADLINE_HPP
