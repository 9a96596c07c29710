#include "omni/bus/executor.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/prctl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "omni/bus/signals.hpp"

namespace omni::bus {

Executor::Executor(Dispatch dispatch)
    : dispatch_mode_(dispatch), wake_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (wake_fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
  // Enough for every source a service has, so notify() never allocates.
  ready_.reserve(256);
  serving_.reserve(256);
}

Executor::~Executor() {
  ::close(wake_fd_);
}

Executor::SourceId Executor::add_source(std::function<void()> drain) {
  std::lock_guard lock(mutex_);
  sources_.push_back(Source{std::move(drain), false});
  return static_cast<SourceId>(sources_.size() - 1);
}

bool Executor::try_run_inline(SourceId id) {
  // The spinning thread itself (a callback whose write is delivered
  // in-process, synchronously) must queue: running a callback inside another
  // would break the one-at-a-time promise, and try_lock by the owner is UB.
  if (owner_ == std::this_thread::get_id() || !dispatch_.try_lock()) return false;
  std::function<void()>* drain = nullptr;
  if (waiting_) {
    std::lock_guard lock(mutex_);
    // After a callback threw, nothing more runs inline before the spinner has rethrown it: the
    // service's state may be half updated, and a second exception would be lost.
    if (ready_.empty() && id < sources_.size() && !sources_[id].pending && !inline_error_)
      drain = &sources_[id].drain;
  }
  bool threw = false;
  if (drain != nullptr) {
    owner_ = std::this_thread::get_id();
    try {
      (*drain)();
    } catch (...) {
      // Out of a DDS thread nothing would catch it and the process would end, the service's
      // own handler unheard: the spinner rethrows it instead (spin_once).
      std::lock_guard lock(mutex_);
      if (!inline_error_) inline_error_ = std::current_exception();
      threw = true;
    }
    owner_ = std::thread::id{};
  }
  // The parked spinner is deliberately not woken: on two cores its wake-up
  // competes with the very threads carrying the next message (measured: +9 us
  // one way). spin_once() therefore returns at its timeout, or when something
  // is queued, not when work was served inline.
  dispatch_.unlock();
  if (threw) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
  }
  return drain != nullptr;
}

void Executor::rethrow_inline_error() {
  std::exception_ptr error;
  {
    std::lock_guard lock(mutex_);
    error = std::exchange(inline_error_, nullptr);
  }
  if (error) std::rethrow_exception(error);
}

void Executor::notify(SourceId id) {
  if (dispatch_mode_ == Dispatch::kInline && try_run_inline(id)) return;
  bool wake = false;
  {
    std::lock_guard lock(mutex_);
    if (id >= sources_.size()) return;
    Source& source = sources_[id];
    if (!source.pending) {
      source.pending = true;
      ready_.push_back(id);
      wake = ready_.size() == 1;
    }
  }
  if (wake) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
  }
}

void Executor::add_timer(std::chrono::nanoseconds period, std::function<void()> callback) {
  if (period <= std::chrono::nanoseconds::zero()) throw std::invalid_argument("timer period <= 0");
  timers_.push_back(Timer{period, Clock::now() + period, std::move(callback)});
}

void Executor::start_timers() {
  // A service adds its timers while it sets up and then spins. Counted from the first spin,
  // a timer's phase is that of whatever the service started just before spinning (hal-sim
  // starts its wall clock there) rather than a random offset from set-up, and a set-up slower
  // than one period does not make every timer due at once.
  const auto now = Clock::now();
  for (Timer& t : timers_) t.next = now + t.period;
  timers_started_ = true;
}

void Executor::anchor_timers(Clock::time_point t0) {
  for (Timer& t : timers_) t.next = t0 + t.period;
  timers_started_ = true;
}

void Executor::precise_timers() {
  // Linux lets a normal thread's timed wait end up to 50 us late (timer slack) to batch
  // wake-ups. A 1 kHz loop stepped from a timer (hal-sim in real time) pays that on every
  // step, as latency between a sample's stamp and its publication; 1 ns is the minimum.
  // Only a thread that runs timers asks for it.
  thread_local bool precise = false;
  if (!precise && !timers_.empty()) precise = ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0;
}

void Executor::spin() {
  while (spin_once(std::chrono::hours(1))) {
  }
}

bool Executor::spin_once(std::chrono::nanoseconds timeout) {
  if (stopped()) return false;
  auto deadline = Clock::now() + timeout;
  std::unique_lock dispatch(dispatch_);
  owner_ = std::this_thread::get_id();
  if (!timers_started_) start_timers();
  precise_timers();
  for (const Timer& t : timers_) deadline = std::min(deadline, t.next);
  bool idle;
  {
    std::lock_guard lock(mutex_);
    idle = ready_.empty();
  }
  if (idle) {
    // Only while parked here may a DDS thread run a callback inline.
    waiting_ = true;
    owner_ = std::thread::id{};
    dispatch.unlock();
    wait_for_work(deadline);
    dispatch.lock();
    owner_ = std::this_thread::get_id();
    waiting_ = false;
  }
  rethrow_inline_error();
  run_ready_sources();
  run_due_timers();
  owner_ = std::thread::id{};
  return !stopped();
}

void Executor::wait_for_work(Clock::time_point deadline) {
  pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {shutdown_fd(), POLLIN, 0}};
  const nfds_t count = fds[1].fd >= 0 ? 2 : 1;
  const auto now = Clock::now();
  // ppoll, not poll: a millisecond-rounded wait would bunch a 1 kHz loop.
  const auto wait = deadline > now
                        ? std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now)
                        : std::chrono::nanoseconds(0);
  const timespec ts{static_cast<time_t>(wait.count() / 1'000'000'000),
                    static_cast<long>(wait.count() % 1'000'000'000)};
  const int rc = ::ppoll(fds, count, &ts, nullptr);
  if (rc > 0 && (fds[0].revents & POLLIN)) {
    std::uint64_t value;
    [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &value, sizeof value);
  }
  if (shutdown_requested()) stop();
}

void Executor::run_ready_sources() {
  {
    std::lock_guard lock(mutex_);
    serving_.swap(ready_);
    // Cleared before draining: a sample that lands mid-drain re-queues the
    // source instead of being stranded until the next notification.
    for (SourceId id : serving_) sources_[id].pending = false;
  }
  for (SourceId id : serving_) {
    std::function<void()>* drain;
    {
      std::lock_guard lock(mutex_);
      drain = &sources_[id].drain;
    }
    (*drain)();
  }
  serving_.clear();
}

void Executor::run_due_timers() {
  const auto now = Clock::now();
  for (Timer& t : timers_) {
    if (t.next > now) continue;
    t.callback();
    while (t.next <= now) t.next += t.period;
  }
}

void Executor::stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

bool Executor::stopped() const {
  std::lock_guard lock(mutex_);
  return stopped_ || shutdown_requested();
}

}  // namespace omni::bus
