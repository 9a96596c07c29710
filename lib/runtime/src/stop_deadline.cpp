#include "omni/runtime/stop_deadline.hpp"

#include "omni/runtime/common_flags.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace omni::runtime {

struct StopDeadline::State {
  std::string who;
  std::chrono::milliseconds budget{};
  Expiry on_expiry;
  int wake_fd = -1;
  std::atomic<const char*> phase{"running"};
  std::atomic<bool> began{false};
  std::atomic<bool> done{false};
  std::atomic<int> exit_code{StopDeadline::kExitCode};

  ~State() {
    if (wake_fd >= 0) ::close(wake_fd);
  }
  void wake() const {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd, &one, sizeof one);
  }
  void drain() const {
    std::uint64_t value = 0;
    [[maybe_unused]] const ssize_t n = ::read(wake_fd, &value, sizeof value);
  }
};

namespace {

// Waits until one of the fds is readable or the timeout (-1: none) passes; true if one was.
bool wait_readable(pollfd* fds, nfds_t count, int timeout_ms) {
  for (;;) {
    const int rc = ::poll(fds, count, timeout_ms);
    if (rc > 0) return true;
    if (rc == 0 || errno != EINTR) return false;
  }
}

}  // namespace

void StopDeadline::watch(const std::shared_ptr<State>& s, int stop_fd) {
  pollfd fds[2] = {{s->wake_fd, POLLIN, 0}, {stop_fd, POLLIN, 0}};
  // A poll that fails (not a signal) is no stop: the deadline gives up rather than end a
  // healthy process.
  if (!wait_readable(fds, stop_fd >= 0 ? 2 : 1, -1) || s->done.load()) return;
  s->began.store(true);
  const bool asked = stop_fd >= 0 && (fds[1].revents & POLLIN) != 0;
  s->exit_code.store(asked ? StopDeadline::kExitCode : StopDeadline::kOwnStopExitCode);
  // The shutdown fd stays readable (nobody reads it): from here only the wake fd is watched.
  s->drain();
  const auto deadline = std::chrono::steady_clock::now() + s->budget;
  while (!s->done.load()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      s->on_expiry(
          fmt::format("{}: still not stopped {:.1f} s after its stop began ({}); ending "
                      "the process with exit code {}",
                      s->who, std::chrono::duration<double>(s->budget).count(), s->phase.load(),
                      s->exit_code.load()));
      return;
    }
    pollfd wake_only{s->wake_fd, POLLIN, 0};
    if (wait_readable(&wake_only, 1, static_cast<int>(left.count()) + 1)) s->drain();
  }
}

StopDeadline::StopDeadline(std::string who, std::chrono::milliseconds budget, int stop_fd,
                           Expiry on_expiry)
    : state_(std::make_shared<State>()), outlives_owner_(!on_expiry) {
  state_->who = std::move(who);
  state_->budget = budget;
  state_->on_expiry = std::move(on_expiry);
  state_->wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (state_->wake_fd < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
  if (!state_->on_expiry) {
    // Straight to stderr: the hung thread may be the one holding the logger's lock.
    // The watcher calls it holding its share of the state.
    state_->on_expiry = [s = state_.get()](const std::string& why) {
      const std::string line = why + "\n";
      [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
      ::_exit(s->exit_code.load());
    };
  }
  watcher_ = std::thread([s = state_, stop_fd] { watch(s, stop_fd); });
}

StopDeadline::~StopDeadline() {
  if (outlives_owner_ && state_->began.load()) {
    // What is left of the process (static destructors, exit()) stays inside the budget; the
    // watcher holds its own share of the state, and ends with the process.
    state_->phase.store("exiting, after the service's own teardown");
    watcher_.detach();
    return;
  }
  state_->done.store(true);
  state_->wake();
  watcher_.join();
}

void StopDeadline::begin() {
  state_->began.store(true);
  state_->wake();
}

void StopDeadline::phase(const char* what) {
  state_->phase.store(what);
}

std::chrono::milliseconds stop_budget_from_env(const char* stop_timeout_s) {
  if (stop_timeout_s == nullptr) return std::chrono::milliseconds(4000);
  // The flags' own check (a whole, finite number within the bounds), for an environment value.
  std::string text(stop_timeout_s);
  if (const std::string error = finite_range(0.1, 600.0)(text); !error.empty()) {
    throw std::invalid_argument("OMNI_STOP_TIMEOUT_S: " + error);
  }
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::stod(text) * 0.8 * 1000.0));
}

}  // namespace omni::runtime
