#pragma once

// Fixed-capacity FIFO of frames waiting out their latency. Preallocated: nothing is allocated
// per frame. When full, a push evicts the oldest frame (the caller stopped popping; losing
// stale poses is what a real link under backlog does too) and reports it.

#include <array>
#include <cstddef>

#include "omni/hal_sim/sensors/mocap_config.hpp"
#include "omni/hal_sim/sensors/mocap_frame.hpp"

namespace omni::hal_sim {

class MocapFrameRing {
 public:
  static constexpr std::size_t kCapacity = kMocapMaxFramesInFlight;

  // False when the ring was full and its oldest frame was dropped to make room.
  bool push(const MocapFrame& frame);
  const MocapFrame& front() const { return frames_[head_]; }  // only when !empty()
  void pop();

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }

 private:
  std::array<MocapFrame, kCapacity> frames_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace omni::hal_sim
