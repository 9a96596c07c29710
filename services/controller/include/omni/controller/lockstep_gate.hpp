#ifndef OMNI_CONTROLLER_LOCKSTEP_GATE_HPP
#define OMNI_CONTROLLER_LOCKSTEP_GATE_HPP

// Pairs each vehicle_state with the allocator_status it must use (DESIGN.md
// §5 rule 2). In lockstep, state k uses the allocator_status answering wrench
// k-1, matched by origin_ns; a state that arrives first waits for it. The
// wait is bounded: a second state can only arrive after the HAL gave up on
// the first one (its step timed out), so with two queued the oldest goes out
// with what there is. The first state after start or a stream reset has no
// predecessor. In real time nothing waits and the latest status is used.
// Storage is fixed; nothing allocates per sample.

#include <array>
#include <cstddef>
#include <cstdint>

#include "omni/msg/allocator_status.hpp"
#include "omni/msg/repeat_filter.hpp"
#include "omni/msg/vehicle_state.hpp"

namespace omni::controller {

class LockstepGate {
 public:
  static constexpr std::size_t kCapacity = 2;

  explicit LockstepGate(bool lockstep) : lockstep_(lockstep) {}

  enum class Arrival : std::uint8_t {
    kQueued,
    kDroppedOldest,  // the queue was full (cannot happen while the caller drains after each push)
    kRepeatQueued,   // the newest state said again while it waits: ignored
    kRepeatRun,      // the newest state said again after it ran: send its wrench again
  };
  Arrival push(const msg::VehicleState& state);
  void on_allocator_status(const msg::AllocatorStatus& status);
  // A status that failed its checks still answered its step: the state waiting for it runs at
  // once, without feedback, instead of waiting for the HAL to say the step again. Its content
  // is never paired.
  void on_refused_allocator_status(std::uint64_t origin_ns);

  // The next state ready to run, with the status it pairs with (nullptr when
  // none applies), or nullptr when nothing is ready. Call sent() with the
  // wrench's origin after running it.
  const msg::VehicleState* next(const msg::AllocatorStatus*& paired);
  void sent(std::uint64_t wrench_origin_ns);

  std::size_t queued() const { return count_; }
  std::uint64_t forced() const { return forced_; }      // states run without their status
  std::uint64_t unpaired() const { return unpaired_; }  // states whose status was refused
  bool lockstep() const { return lockstep_; }

 private:
  bool lockstep_;
  std::array<msg::VehicleState, kCapacity> queue_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  msg::AllocatorStatus latest_{};
  bool have_status_ = false;
  std::uint64_t refused_origin_ = 0;
  bool have_refused_ = false;
  bool have_previous_ = false;
  std::uint64_t previous_origin_ = 0;
  std::uint32_t clock_id_ = 0;
  std::uint32_t reset_count_ = 0;
  bool popped_ = false;
  msg::RepeatFilter pushed_;
  std::uint64_t forced_ = 0;
  std::uint64_t unpaired_ = 0;
};

}  // namespace omni::controller

#endif
