// Pairing of states with the allocator_status answering the previous wrench.
#include <gtest/gtest.h>

#include "omni/controller/lockstep_gate.hpp"

namespace omni::controller {
namespace {

msg::VehicleState state(std::uint64_t k, std::uint32_t clock = 1) {
  msg::VehicleState s;
  s.hdr = {k * 1000, k * 1000, k, clock};
  return s;
}

msg::AllocatorStatus status(std::uint64_t origin, std::uint64_t seq) {
  msg::AllocatorStatus a;
  a.hdr = {origin, origin, seq, 1};
  return a;
}

// A lockstep gate past its first state, which had no predecessor, and that state's wrench.
class LockstepGateAfterFirstStep : public ::testing::Test {
 protected:
  LockstepGateAfterFirstStep() {
    g.push(state(1));
    g.sent(g.next(paired)->hdr.origin_ns);
  }
  LockstepGate g{true};
  const msg::AllocatorStatus* paired = nullptr;
};

TEST(LockstepGate, FirstStateRunsAtOnceThenEachWaitsForItsPredecessorsStatus) {
  LockstepGate g(true);
  const msg::AllocatorStatus* paired = nullptr;
  g.push(state(1));
  const auto* s = g.next(paired);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(paired, nullptr) << "no predecessor";
  g.sent(s->hdr.origin_ns);

  g.push(state(2));
  EXPECT_EQ(g.next(paired), nullptr) << "waits for the status of wrench 1";
  g.on_allocator_status(status(999, 1));  // some other step's
  EXPECT_EQ(g.next(paired), nullptr);
  g.on_allocator_status(status(1000, 2));
  s = g.next(paired);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->hdr.seq, 2u);
  ASSERT_NE(paired, nullptr);
  EXPECT_EQ(paired->hdr.seq, 2u);
  g.sent(s->hdr.origin_ns);
}

TEST_F(LockstepGateAfterFirstStep, StatusArrivingFirstIsUsedAtOnce) {
  g.on_allocator_status(status(1000, 5));
  g.push(state(2));
  const auto* s = g.next(paired);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(paired->hdr.seq, 5u);
}

TEST_F(LockstepGateAfterFirstStep, ALostStatusCannotStallTheLoop) {
  g.push(state(2));
  EXPECT_EQ(g.next(paired), nullptr);
  g.push(state(3));  // the HAL stepped on without our command: its status is gone
  const auto* s = g.next(paired);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->hdr.seq, 2u);
  EXPECT_EQ(paired, nullptr);
  EXPECT_EQ(g.forced(), 1u);
}

// A status the controller refused (not finite, absurd) still answered its step: the state runs
// at once without it, and the last good status is not paired in its place.
TEST_F(LockstepGateAfterFirstStep, ARefusedStatusReleasesItsStateUnpaired) {
  g.on_allocator_status(status(1000, 1));
  g.push(state(2));
  g.sent(g.next(paired)->hdr.origin_ns);
  ASSERT_NE(paired, nullptr);

  g.push(state(3));
  g.on_refused_allocator_status(999);  // another step's refusal does not release it
  EXPECT_EQ(g.next(paired), nullptr);
  g.on_refused_allocator_status(2000);
  const auto* s = g.next(paired);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->hdr.seq, 3u);
  EXPECT_EQ(paired, nullptr) << "status 1 answered wrench 1, not wrench 2";
  EXPECT_EQ(g.unpaired(), 1u);
  EXPECT_EQ(g.forced(), 0u);
  g.sent(s->hdr.origin_ns);

  // The next step waits for its own status again.
  g.push(state(4));
  EXPECT_EQ(g.next(paired), nullptr);
  g.on_allocator_status(status(3000, 3));
  ASSERT_NE(g.next(paired), nullptr);
  ASSERT_NE(paired, nullptr);
  EXPECT_EQ(paired->hdr.seq, 3u);
}

TEST_F(LockstepGateAfterFirstStep, ANewClockHasNoPredecessor) {
  g.push(state(1, 2));
  EXPECT_NE(g.next(paired), nullptr);
}

// The HAL's first step said again: a state still waiting is not queued twice, and one that
// has run asks for its wrench again rather than counting as a stamp that did not advance.
TEST(LockstepGate, ARepeatedStateIsNotQueuedTwice) {
  using Arrival = LockstepGate::Arrival;
  LockstepGate g(true);
  const msg::AllocatorStatus* paired = nullptr;
  EXPECT_EQ(g.push(state(1)), Arrival::kQueued);
  g.sent(g.next(paired)->hdr.origin_ns);
  EXPECT_EQ(g.push(state(1)), Arrival::kRepeatRun);
  EXPECT_EQ(g.queued(), 0u);
  EXPECT_EQ(g.push(state(2)), Arrival::kQueued);
  EXPECT_EQ(g.push(state(2)), Arrival::kRepeatQueued);
  EXPECT_EQ(g.queued(), 1u);
  msg::VehicleState next_seq = state(2);
  ++next_seq.hdr.seq;  // same stamp, another sample: for the controller to judge
  EXPECT_EQ(g.push(next_seq), Arrival::kQueued);
  EXPECT_EQ(g.queued(), 2u);
}

TEST(LockstepGate, RealTimeNeverWaitsAndUsesTheLatest) {
  LockstepGate g(false);
  const msg::AllocatorStatus* paired = nullptr;
  g.push(state(1));
  g.sent(g.next(paired)->hdr.origin_ns);
  g.push(state(2));
  EXPECT_NE(g.next(paired), nullptr);
  EXPECT_EQ(paired, nullptr);
  g.on_allocator_status(status(1, 9));
  g.push(state(3));
  g.next(paired);
  ASSERT_NE(paired, nullptr);
  EXPECT_EQ(paired->hdr.seq, 9u);
}

}  // namespace
}  // namespace omni::controller
