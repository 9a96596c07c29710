#include "omni/controller/lockstep_gate.hpp"

namespace omni::controller {

LockstepGate::Arrival LockstepGate::push(const msg::VehicleState& state) {
  if (pushed_.repeat(state.hdr)) return count_ > 0 ? Arrival::kRepeatQueued : Arrival::kRepeatRun;
  Arrival arrival = Arrival::kQueued;
  if (count_ == kCapacity) {
    head_ = (head_ + 1) % kCapacity;
    --count_;
    arrival = Arrival::kDroppedOldest;
  }
  queue_[(head_ + count_) % kCapacity] = state;
  ++count_;
  return arrival;
}

void LockstepGate::on_allocator_status(const msg::AllocatorStatus& status) {
  latest_ = status;
  have_status_ = true;
}

void LockstepGate::on_refused_allocator_status(std::uint64_t origin_ns) {
  refused_origin_ = origin_ns;
  have_refused_ = true;
}

const msg::VehicleState* LockstepGate::next(const msg::AllocatorStatus*& paired) {
  paired = nullptr;
  if (count_ == 0) return nullptr;
  const msg::VehicleState& s = queue_[head_];
  // A new clock or a re-initialised estimate starts a new stream.
  if (popped_ && (s.hdr.clock_id != clock_id_ || s.reset_count != reset_count_)) {
    have_previous_ = false;
    have_refused_ = false;  // origins of the old stream say nothing of the new one's
  }
  if (lockstep_ && have_previous_) {
    const bool matched = have_status_ && latest_.hdr.origin_ns == previous_origin_;
    const bool refused = !matched && have_refused_ && refused_origin_ == previous_origin_;
    if (!matched && !refused && count_ < kCapacity) return nullptr;
    if (refused) {
      ++unpaired_;
      have_refused_ = false;
    } else if (!matched) {
      ++forced_;
    }
    if (matched) paired = &latest_;
  } else if (!lockstep_ && have_status_) {
    paired = &latest_;
  }
  clock_id_ = s.hdr.clock_id;
  reset_count_ = s.reset_count;
  popped_ = true;
  head_ = (head_ + 1) % kCapacity;
  --count_;
  return &s;
}

void LockstepGate::sent(std::uint64_t wrench_origin_ns) {
  previous_origin_ = wrench_origin_ns;
  have_previous_ = true;
}

}  // namespace omni::controller
