#ifndef OMNI_BUS_EXECUTOR_HPP
#define OMNI_BUS_EXECUTOR_HPP

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <vector>

namespace omni::bus {

// Runs every callback of a node on the one thread that calls spin(), so
// service code never needs a lock. DDS threads only mark a source ready
// (notify) and wake the spinning thread through an eventfd; the spinning
// thread then drains the source itself, in the order the sources became
// ready. Timers run on the same thread. Nothing here knows about DDS, so the
// ordering can be tested without it.
class Executor {
 public:
  using SourceId = std::uint32_t;
  using Clock = std::chrono::steady_clock;

  Executor();
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // `drain` takes everything the source has; it runs on the spinning thread.
  SourceId add_source(std::function<void()> drain);
  // Thread-safe and cheap; repeated notifications before the drain coalesce.
  void notify(SourceId id);

  // Runs `callback` every `period`, first after one period. Missed periods are
  // skipped rather than bunched up.
  void add_timer(std::chrono::nanoseconds period, std::function<void()> callback);

  // Spins until stop() or a SIGINT/SIGTERM (see signals.hpp).
  void spin();
  // Serves what is ready, waiting at most `timeout` for something to arrive.
  // Returns false once the executor is stopped.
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

  void wait_for_work(Clock::time_point deadline);
  void run_ready_sources();
  void run_due_timers();

  int wake_fd_ = -1;
  mutable std::mutex mutex_;
  std::deque<Source> sources_;  // deque: references stay valid as sources are added
  std::vector<SourceId> ready_;
  std::vector<SourceId> serving_;
  std::vector<Timer> timers_;
  bool stopped_ = false;
};

}  // namespace omni::bus

#endif  // OMNI_BUS_EXECUTOR_HPP
