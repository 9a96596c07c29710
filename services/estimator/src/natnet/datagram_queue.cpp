#include "omni/estimator/natnet/datagram_queue.hpp"

#include <algorithm>

namespace omni::estimator::natnet {

void DatagramQueue::push(std::span<const std::uint8_t> datagram, std::uint64_t arrival_ns) {
  std::lock_guard<std::mutex> lock(m_);
  if (count_ == kSlots) {
    head_ = (head_ + 1) % kSlots;
    --count_;
    ++dropped_;
  }
  Slot& s = slots_[(head_ + count_) % kSlots];
  s.size = std::min(datagram.size(), kMaxBytes);
  std::copy_n(datagram.begin(), s.size, s.bytes.begin());
  s.arrival_ns = arrival_ns;
  ++count_;
}

bool DatagramQueue::pop() {
  std::lock_guard<std::mutex> lock(m_);
  if (count_ == 0) return false;
  work_.size = slots_[head_].size;
  std::copy_n(slots_[head_].bytes.begin(), work_.size, work_.bytes.begin());
  work_.arrival_ns = slots_[head_].arrival_ns;
  head_ = (head_ + 1) % kSlots;
  --count_;
  return true;
}

std::uint64_t DatagramQueue::dropped() const {
  std::lock_guard<std::mutex> lock(m_);
  return dropped_;
}

}  // namespace omni::estimator::natnet
