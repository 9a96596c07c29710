// An allocator that breaks its contract (a non-finite answer) in flight: the pipeline holds the
// last good command for that wrench and hands the next ones to pseudo_inverse.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>

#include "allocator_test_support.hpp"
#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/allocator/allocator_registry.hpp"
#include "omni/msg/command.hpp"

namespace omni::allocator {
namespace {

using testing::hover;
using testing::wrench_msg;

// The pseudo-inverse's answer, with rotor 0's thrust made NaN while `broken` says so. With
// `clamps`, it then ends as the project's allocators do, with the model's clamp, which turns the
// NaN into idle thrust.
class FaultyAllocator final : public Allocator {
 public:
  FaultyAllocator(const AllocationModel& model, const bool& broken, bool clamps)
      : model_(model),
        inner_(make_allocator("pseudo_inverse", model)),
        broken_(broken),
        clamps_(clamps) {}
  std::string_view name() const override { return "faulty"; }
  const char* refuses_mode(std::uint8_t) const override { return nullptr; }
  void allocate(const model::WrenchVector& demand, RotorSetpoints& out) override {
    inner_->allocate(demand, out);
    if (broken_) out.thrust_n[0] = std::numeric_limits<double>::quiet_NaN();
    if (clamps_) model_.enforce_limits(out);
  }

 private:
  const AllocationModel& model_;
  std::unique_ptr<Allocator> inner_;
  const bool& broken_;
  bool clamps_;
};

PipelineOptions with_faulty(const bool& broken, std::string active, double blend_window_s,
                            bool clamps = false) {
  PipelineOptions o;
  o.allocator = std::move(active);
  o.blend_window_s = blend_window_s;
  o.extra_allocators.push_back([&broken, clamps](const AllocationModel& m) {
    return std::make_unique<FaultyAllocator>(m, broken, clamps);
  });
  return o;
}

// A wrench the two allocators answer differently from hover, so a held command is told apart.
model::WrenchVector push(const AllocationModel& m, double fx) {
  model::WrenchVector v = hover(m);
  v(kFx) = fx;
  return v;
}

bool finite(const msg::ActuatorCommand& c) {
  for (int i = 0; i < c.rotor_count; ++i) {
    if (!std::isfinite(c.thrust_n[i]) || !std::isfinite(c.tilt_rad[i]) ||
        !std::isfinite(c.speed_rad_s[i])) {
      return false;
    }
  }
  return true;
}

// The fault was reported, in words that say each of `words`.
void expect_fault(const AllocatorPipeline::Output& out, std::initializer_list<const char*> words) {
  ASSERT_NE(out.faulty_answer, nullptr);
  for (const char* w : words) {
    EXPECT_NE(std::string(out.faulty_answer).find(w), std::string::npos) << out.faulty_answer;
  }
}

// The next wrench is answered as the allocator `name` alone answers it.
void expect_served_by(AllocatorPipeline& alloc, const char* name, const model::WrenchVector& v,
                      std::uint64_t k) {
  AllocatorPipeline reference(testing::x500(), {.allocator = name});
  const auto& next = alloc.on_wrench(wrench_msg(v, k));
  const auto& expected = reference.on_wrench(wrench_msg(v, 1));
  EXPECT_EQ(next.faulty_answer, nullptr);
  EXPECT_EQ(next.command.allocator, name);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(next.command.thrust_n[i], expected.command.thrust_n[i], 1e-9) << i;
}

// Asks for `name` and runs one wrench of the blend; its command is the last good one.
msg::ActuatorCommand swap_and_blend(AllocatorPipeline& alloc, const char* name,
                                    const model::WrenchVector& v, std::uint64_t k) {
  const char* reason = "";
  EXPECT_EQ(alloc.request_swap(name, reason), msg::ACK_ACCEPTED) << reason;
  const auto& blended = alloc.on_wrench(wrench_msg(v, k));
  EXPECT_TRUE(blended.status.blending);
  EXPECT_EQ(blended.faulty_answer, nullptr);
  return blended.command;
}

TEST(AllocatorFault, ANonFiniteAnswerHoldsTheLastGoodCommandThenThePseudoInverseServes) {
  bool broken = false;
  AllocatorPipeline alloc(testing::x500(), with_faulty(broken, "faulty", 0.0));
  ASSERT_EQ(alloc.active_allocator(), "faulty");
  std::uint64_t k = 0;
  const msg::ActuatorCommand good =
      alloc.on_wrench(wrench_msg(push(alloc.model(), 1.0), ++k)).command;
  ASSERT_TRUE(finite(good));

  broken = true;
  const auto& out = alloc.on_wrench(wrench_msg(push(alloc.model(), 3.0), ++k));
  expect_fault(out, {"faulty answered", "pseudo_inverse serves"});
  EXPECT_TRUE(out.answer);
  EXPECT_TRUE(out.command.armed);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(out.command.thrust_n[i], good.thrust_n[i]) << i;
    EXPECT_EQ(out.command.tilt_rad[i], good.tilt_rad[i]) << i;
    EXPECT_EQ(out.command.speed_rad_s[i], good.speed_rad_s[i]) << i;
  }
  EXPECT_EQ(alloc.faulty_answers(), 1u);
  EXPECT_EQ(alloc.rejected(), 0u) << "the wrench was good; the answer was not";
  EXPECT_EQ(alloc.active_allocator(), "pseudo_inverse");
  expect_served_by(alloc, "pseudo_inverse", push(alloc.model(), 3.0), ++k);
}

TEST(AllocatorFault, AFaultOfTheAllocatorBlendedInEndsTheBlendOnTheHeldCommand) {
  bool broken = false;
  AllocatorPipeline alloc(testing::x500(), with_faulty(broken, "pseudo_inverse", 0.05));
  const model::WrenchVector v = push(alloc.model(), 1.0);
  std::uint64_t k = 0;
  for (int n = 0; n < 3; ++n) alloc.on_wrench(wrench_msg(v, ++k));
  const msg::ActuatorCommand last_good = swap_and_blend(alloc, "faulty", v, ++k);

  broken = true;
  const auto& out = alloc.on_wrench(wrench_msg(v, ++k));
  expect_fault(out, {"faulty answered"});
  EXPECT_TRUE(finite(out.command));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out.command.thrust_n[i], last_good.thrust_n[i]) << i;
  EXPECT_FALSE(out.status.blending) << "a blend would carry the faulty answer along";
  EXPECT_EQ(alloc.active_allocator(), "pseudo_inverse");
  expect_served_by(alloc, "pseudo_inverse", v, ++k);
}

TEST(AllocatorFault, AFaultOfTheAllocatorBlendedOutKeepsTheOneChosen) {
  bool broken = false;
  AllocatorPipeline alloc(testing::x500(), with_faulty(broken, "faulty", 0.05));
  const model::WrenchVector v = push(alloc.model(), 1.0);
  std::uint64_t k = 0;
  for (int n = 0; n < 3; ++n) alloc.on_wrench(wrench_msg(v, ++k));
  const msg::ActuatorCommand last_good = swap_and_blend(alloc, "constrained", v, ++k);

  broken = true;
  const auto& out = alloc.on_wrench(wrench_msg(v, ++k));
  expect_fault(out, {"faulty answered", "while blending to constrained"});
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out.command.thrust_n[i], last_good.thrust_n[i]) << i;
  EXPECT_FALSE(out.status.blending);
  EXPECT_EQ(alloc.active_allocator(), "constrained") << "the operator's choice was not at fault";
  expect_served_by(alloc, "constrained", v, ++k);
}

// The registry's allocators end with the model's clamp, which makes a NaN idle thrust: that
// must not hide the fault.
TEST(AllocatorFault, AFaultTheAllocatorsOwnClampHidIsStillCaught) {
  bool broken = false;
  AllocatorPipeline alloc(testing::x500(), with_faulty(broken, "faulty", 0.0, /*clamps=*/true));
  std::uint64_t k = 0;
  const msg::ActuatorCommand good =
      alloc.on_wrench(wrench_msg(push(alloc.model(), 1.0), ++k)).command;
  broken = true;
  const auto& out = alloc.on_wrench(wrench_msg(push(alloc.model(), 1.0), ++k));
  ASSERT_NE(out.faulty_answer, nullptr);
  EXPECT_EQ(out.command.thrust_n[0], good.thrust_n[0]) << "idle thrust on rotor 0 went out";
  EXPECT_EQ(alloc.active_allocator(), "pseudo_inverse");
}

TEST(AllocatorFault, AFaultOnTheFirstArmedWrenchHoldsIdleNotAnEarlierFlight) {
  bool broken = false;
  AllocatorPipeline alloc(testing::x500(), with_faulty(broken, "faulty", 0.0));
  std::uint64_t k = 0;
  ASSERT_TRUE(finite(alloc.on_wrench(wrench_msg(push(alloc.model(), 2.0), ++k)).command));
  msg::WrenchSetpoint down = wrench_msg(hover(alloc.model()), ++k);
  down.armed = false;
  down.status = msg::WRENCH_DISARMED;
  alloc.on_wrench(down);

  broken = true;
  const auto& out = alloc.on_wrench(wrench_msg(push(alloc.model(), 2.0), ++k));
  ASSERT_NE(out.faulty_answer, nullptr);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(out.command.thrust_n[i], alloc.model().limits(i).thrust_min_n) << i;
    EXPECT_EQ(out.command.tilt_rad[i], 0.0) << i;
  }
}

TEST(AllocatorFault, AnExtraAllocatorMayNotTakeARegisteredName) {
  PipelineOptions o;
  o.extra_allocators.push_back(
      [](const AllocationModel& m) { return make_allocator("constrained", m); });
  EXPECT_THROW(AllocatorPipeline(testing::x500(), o), std::invalid_argument);
}

}  // namespace
}  // namespace omni::allocator
