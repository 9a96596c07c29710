#include "omni/hal_sim/sensors/mocap_frame_ring.hpp"

namespace omni::hal_sim {

bool MocapFrameRing::push(const MocapFrame& frame) {
  bool kept_all = true;
  if (size_ == kCapacity) {
    pop();
    kept_all = false;
  }
  frames_[(head_ + size_) % kCapacity] = frame;
  ++size_;
  return kept_all;
}

void MocapFrameRing::pop() {
  if (size_ == 0) return;
  head_ = (head_ + 1) % kCapacity;
  --size_;
}

}  // namespace omni::hal_sim
