#ifndef OMNI_BUS_EXECUTOR_HPP
#define OMNI_BUS_EXECUTOR_HPP

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace omni::bus {

// Serialises every callback of a node, so service code never needs a lock:
// no two callbacks (sources or timers) ever run at the same time, and none
// runs outside a spin()/spin_once() call.
//
// A DDS thread announces data with notify(). In kSpinThread mode it only
// queues the source and wakes the spinning thread through an eventfd, which
// then drains sources in the order they became ready. That wake-up (a
// context switch, ~10 us here) is paid at every hop of the pipeline, so the
// default, kInline, lets the notifying thread drain the source itself when
// the spinning thread is idle in its wait and nothing is queued ahead: the
// callback then runs on the DDS thread under the executor's dispatch lock,
// as a raw DDS listener would, and the spinning thread waits for it.
// Nothing here knows about DDS, so the ordering can be tested without it.
class Executor {
 public:
  using SourceId = std::uint32_t;
  using Clock = std::chrono::steady_clock;
  enum class Dispatch : std::uint8_t { kInline, kSpinThread };

  explicit Executor(Dispatch dispatch = Dispatch::kInline);
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // `drain` takes everything the source has; it runs on the spinning thread.
  SourceId add_source(std::function<void()> drain);
  // Thread-safe and cheap; repeated notifications before the drain coalesce.
  void notify(SourceId id);

  // Runs `callback` every `period`, first one period after the first spin (or
  // after this call, once spinning). Missed periods are skipped rather than
  // bunched up. The thread spinning timers gets the minimum timer slack, so
  // they fire within microseconds of their deadline.
  void add_timer(std::chrono::nanoseconds period, std::function<void()> callback);
  // Counts the timers added so far from `t0` instead of from the first spin: a loop stepped
  // by a timer whose clock starts at t0 (hal-sim's wall zero) then ticks on its own grid, and
  // whatever runs between t0 and the first spin does not become a constant lag of every step.
  void anchor_timers(Clock::time_point t0);

  // Spins until stop() or a SIGINT/SIGTERM (see signals.hpp).
  void spin();
  // Serves what is queued, waiting at most `timeout` for something to be
  // queued. Work a DDS thread served inline meanwhile does not end the wait.
  // Returns false once the executor is stopped. An exception a callback threw
  // on a DDS thread is rethrown here, on the spinning thread.
  bool spin_once(std::chrono::nanoseconds timeout);
  // Thread-safe; also wakes a spin_once that is waiting.
  void stop();
  bool stopped() const;

 private:
  struct Source {
    std::function<void()> drain;
    bool pending = false;
  };
  struct Timer {
    std::chrono::nanoseconds period;
    Clock::time_point next;
    std::function<void()> callback;
  };

  void start_timers();
  void precise_timers();
  void wait_for_work(Clock::time_point deadline);
  void run_ready_sources();
  void run_due_timers();
  bool try_run_inline(SourceId id);
  void rethrow_inline_error();

  Dispatch dispatch_mode_;
  int wake_fd_ = -1;
  // Held while any callback runs; `waiting_` and `owner_` are guarded by it.
  std::mutex dispatch_;
  bool waiting_ = false;
  std::atomic<std::thread::id> owner_{};
  mutable std::mutex mutex_;
  std::deque<Source> sources_;  // deque: references stay valid as sources are added
  std::vector<SourceId> ready_;
  std::vector<SourceId> serving_;
  std::vector<Timer> timers_;  // only the spinning thread touches them
  bool timers_started_ = false;
  bool stopped_ = false;
  std::exception_ptr inline_error_;  // guarded by mutex_
};

}  // namespace omni::bus

#endif  // OMNI_BUS_EXECUTOR_HPP
