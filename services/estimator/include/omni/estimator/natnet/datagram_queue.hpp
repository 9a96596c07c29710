#ifndef OMNI_ESTIMATOR_NATNET_DATAGRAM_QUEUE_HPP
#define OMNI_ESTIMATOR_NATNET_DATAGRAM_QUEUE_HPP

// Motive's datagrams cross from the NatNet client's thread to the executor through a small fixed
// ring, allocated once. When the executor falls behind, the oldest are dropped and counted: a
// newer pose supersedes them. One drainer at a time: the executor's dispatch lock serialises its
// source's callback, whichever thread runs it (inline dispatch may run it on the client's).

#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>

namespace omni::estimator::natnet {

class DatagramQueue {
 public:
  static constexpr std::size_t kSlots = 16;
  // A UDP datagram's largest payload; anything longer is cut to it.
  static constexpr std::size_t kMaxBytes = 65536;

  void push(std::span<const std::uint8_t> datagram, std::uint64_t arrival_ns);

  // Hands each queued datagram, oldest first, to f(span, arrival_ns), without holding the lock
  // while f runs: the client thread keeps pushing meanwhile.
  template <class F>
  void drain(F&& f) {
    while (pop())
      f(std::span<const std::uint8_t>(work_.bytes.data(), work_.size), work_.arrival_ns);
  }

  std::uint64_t dropped() const;

 private:
  struct Slot {
    std::array<std::uint8_t, kMaxBytes> bytes{};
    std::size_t size = 0;
    std::uint64_t arrival_ns = 0;
  };
  // Moves the oldest into work_; false when none is queued.
  bool pop();

  mutable std::mutex m_;
  std::array<Slot, kSlots> slots_{};
  Slot work_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace omni::estimator::natnet

#endif  // OMNI_ESTIMATOR_NATNET_DATAGRAM_QUEUE_HPP
