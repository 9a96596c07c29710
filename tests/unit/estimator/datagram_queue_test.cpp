// The ring between the NatNet client's thread and the estimator's executor.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "omni/estimator/natnet/datagram_queue.hpp"

namespace omni::estimator::natnet {
namespace {

// A datagram whose every byte after its number is known from that number and its position.
std::vector<std::uint8_t> numbered(std::uint32_t n, std::size_t size = 8) {
  std::vector<std::uint8_t> d(size);
  for (std::size_t i = 0; i < size; ++i) d[i] = static_cast<std::uint8_t>(n * 31 + i * 7);
  std::memcpy(d.data(), &n, sizeof n);
  return d;
}

std::uint32_t number_of(std::span<const std::uint8_t> d) {
  std::uint32_t n = 0;
  std::memcpy(&n, d.data(), sizeof n);
  return n;
}

struct Drained {
  std::vector<std::vector<std::uint8_t>> bytes;
  std::vector<std::uint32_t> numbers;
  std::vector<std::uint64_t> arrivals;
  std::vector<std::size_t> sizes;
};

Drained drain(DatagramQueue& q) {
  Drained out;
  q.drain([&](std::span<const std::uint8_t> d, std::uint64_t arrival_ns) {
    out.bytes.emplace_back(d.begin(), d.end());
    out.numbers.push_back(number_of(d));
    out.arrivals.push_back(arrival_ns);
    out.sizes.push_back(d.size());
  });
  return out;
}

TEST(DatagramQueue, HandsOnDatagramsOldestFirstWithTheirArrivalAndLength) {
  auto q = std::make_unique<DatagramQueue>();
  q->push(numbered(1, 8), 100);
  q->push(numbered(2, 300), 200);
  const Drained d = drain(*q);
  EXPECT_EQ(d.numbers, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(d.arrivals, (std::vector<std::uint64_t>{100, 200}));
  EXPECT_EQ(d.sizes, (std::vector<std::size_t>{8, 300}));
  ASSERT_EQ(d.bytes.size(), 2u);
  EXPECT_EQ(d.bytes[0], numbered(1, 8));
  EXPECT_EQ(d.bytes[1], numbered(2, 300)) << "every byte, not only the first few";
  EXPECT_TRUE(drain(*q).numbers.empty()) << "a drained datagram is not handed on again";
  EXPECT_EQ(q->dropped(), 0u);
}

TEST(DatagramQueue, WhenFullTheOldestAreDroppedAndCounted) {
  auto q = std::make_unique<DatagramQueue>();
  const std::uint32_t pushed = DatagramQueue::kSlots + 5;
  for (std::uint32_t i = 0; i < pushed; ++i) q->push(numbered(i), i);
  EXPECT_EQ(q->dropped(), 5u);
  const Drained d = drain(*q);
  ASSERT_EQ(d.numbers.size(), DatagramQueue::kSlots);
  for (std::size_t i = 0; i < d.numbers.size(); ++i) EXPECT_EQ(d.numbers[i], 5 + i);
  // The ring goes on working past its wrap.
  q->push(numbered(99), 99);
  EXPECT_EQ(drain(*q).numbers, (std::vector<std::uint32_t>{99}));
  EXPECT_EQ(q->dropped(), 5u);
}

TEST(DatagramQueue, ADatagramLongerThanASlotIsCutToIt) {
  auto q = std::make_unique<DatagramQueue>();
  q->push(numbered(3, DatagramQueue::kMaxBytes + 100), 1);
  const Drained d = drain(*q);
  ASSERT_EQ(d.sizes.size(), 1u);
  EXPECT_EQ(d.sizes[0], DatagramQueue::kMaxBytes);
  std::vector<std::uint8_t> head = numbered(3, DatagramQueue::kMaxBytes + 100);
  head.resize(DatagramQueue::kMaxBytes);
  EXPECT_EQ(d.bytes[0], head);
}

// The client's thread pushes while the executor drains: every datagram is handed on in order or
// counted as dropped.
TEST(DatagramQueue, APushingThreadNeitherLosesUncountedDatagramsNorReordersThem) {
  auto q = std::make_unique<DatagramQueue>();
  constexpr std::uint32_t kPushed = 20'000;
  std::atomic<bool> done{false};
  std::thread client([&] {
    for (std::uint32_t i = 1; i <= kPushed; ++i) q->push(numbered(i, 64), i);
    done = true;
  });
  std::vector<std::uint32_t> seen;
  while (!done) {
    for (std::uint32_t n : drain(*q).numbers) seen.push_back(n);
  }
  client.join();
  for (std::uint32_t n : drain(*q).numbers) seen.push_back(n);
  EXPECT_EQ(seen.size() + q->dropped(), kPushed);
  for (std::size_t i = 1; i < seen.size(); ++i) ASSERT_LT(seen[i - 1], seen[i]) << i;
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), kPushed) << "the newest datagram is never the one dropped";
}

TEST(DatagramQueue, APushFromInsideTheDrainIsHandedOnInTheSameDrain) {
  auto q = std::make_unique<DatagramQueue>();
  q->push(numbered(1), 1);
  std::vector<std::uint32_t> seen;
  q->drain([&](std::span<const std::uint8_t> d, std::uint64_t) {
    seen.push_back(number_of(d));
    if (seen.size() == 1) q->push(numbered(2), 2);
  });
  EXPECT_EQ(seen, (std::vector<std::uint32_t>{1, 2}));
}

}  // namespace
}  // namespace omni::estimator::natnet
