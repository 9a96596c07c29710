// The service's logic without DDS: one answer per wrench, arming, live swap, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "allocator_test_support.hpp"
#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/msg/command.hpp"

namespace omni::allocator {
namespace {

using testing::hover;
using testing::wrench_msg;

void expect_within_limits(const AllocatorPipeline& p, const msg::ActuatorCommand& c) {
  ASSERT_EQ(c.rotor_count, p.model().rotor_count());
  for (int i = 0; i < c.rotor_count; ++i) {
    const RotorLimits& lim = p.model().limits(i);
    ASSERT_TRUE(std::isfinite(c.thrust_n[i]) && std::isfinite(c.tilt_rad[i]) &&
                std::isfinite(c.speed_rad_s[i]));
    EXPECT_GE(c.thrust_n[i], 0.0);
    EXPECT_LE(c.thrust_n[i], lim.thrust_max_n);
    EXPECT_LE(c.speed_rad_s[i], std::sqrt(lim.thrust_max_n / lim.k_T_n_per_rad2_s2));
    EXPECT_GE(c.tilt_rad[i], lim.tilt_min_rad);
    EXPECT_LE(c.tilt_rad[i], lim.tilt_max_rad);
  }
}

// No rotor's thrust or tilt moves further from `last` to `now` than one of `steps` steps of a
// blend between the answers `a` and `b` does.
void expect_no_step_beyond_blend(const msg::ActuatorCommand& now, const msg::ActuatorCommand& last,
                                 const msg::ActuatorCommand& a, const msg::ActuatorCommand& b,
                                 double steps, int n) {
  for (int i = 0; i < 4; ++i) {
    const double bound_t = std::abs(b.thrust_n[i] - a.thrust_n[i]) / steps;
    const double bound_b = std::abs(b.tilt_rad[i] - a.tilt_rad[i]) / steps;
    EXPECT_LE(std::abs(now.thrust_n[i] - last.thrust_n[i]), bound_t + 1e-9) << n << " rotor " << i;
    EXPECT_LE(std::abs(now.tilt_rad[i] - last.tilt_rad[i]), bound_b + 1e-9) << n << " rotor " << i;
  }
}

bool motors_safe(const msg::ActuatorCommand& c) {
  for (int i = 0; i < c.rotor_count; ++i) {
    if (c.thrust_n[i] != 0.0 || c.speed_rad_s[i] != 0.0 || c.tilt_rad[i] != 0.0) return false;
  }
  return !c.armed;
}

TEST(AllocatorPipeline, AnswersEveryWrenchCarryingItsOrigin) {
  AllocatorPipeline alloc(testing::x500());
  for (std::uint64_t k = 1; k <= 5; ++k) {
    msg::WrenchSetpoint w = wrench_msg(hover(alloc.model()), k);
    w.hdr.origin_ns = 1000 + k;
    const auto& out = alloc.on_wrench(w);
    EXPECT_EQ(out.command.hdr.origin_ns, w.hdr.origin_ns);
    EXPECT_EQ(out.status.hdr.origin_ns, w.hdr.origin_ns);
    EXPECT_EQ(out.command.hdr.stamp_ns, w.hdr.stamp_ns);
    EXPECT_EQ(out.command.hdr.clock_id, 7u);
    EXPECT_EQ(out.command.hdr.seq, k);
    EXPECT_TRUE(out.command.armed);
    EXPECT_EQ(out.command.allocator, "pseudo_inverse");
    EXPECT_EQ(out.status.allocator, "pseudo_inverse");
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.command.thrust_n[i], 2.045 * 9.80665 / 4, 1e-9);
    EXPECT_FALSE(out.status.saturated);
  }
}

TEST(AllocatorPipeline, DisarmedKilledAndDisarmedStatusAreMotorsSafe) {
  AllocatorPipeline alloc(testing::x500());
  std::uint64_t k = 0;
  msg::WrenchSetpoint w = wrench_msg(hover(alloc.model()), ++k);
  w.armed = false;
  EXPECT_TRUE(motors_safe(alloc.on_wrench(w).command));
  w = wrench_msg(hover(alloc.model()), ++k);
  w.status = msg::WRENCH_KILL;
  EXPECT_TRUE(motors_safe(alloc.on_wrench(w).command));
  w = wrench_msg(hover(alloc.model()), ++k);
  w.status = msg::WRENCH_DISARMED;
  EXPECT_TRUE(motors_safe(alloc.on_wrench(w).command));
  w = wrench_msg(hover(alloc.model()), ++k);
  w.status = msg::WRENCH_FAILSAFE;
  EXPECT_TRUE(alloc.on_wrench(w).command.armed);
}

TEST(AllocatorPipeline, StartsWithTheConfiguredAllocatorAndRefusesUnknownNames) {
  AllocatorPipeline alloc(testing::x500(), {.allocator = "constrained"});
  EXPECT_EQ(alloc.active_allocator(), "constrained");
  try {
    AllocatorPipeline bad(testing::x500(), {.allocator = "magic"});
    FAIL() << "an unknown allocator was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pseudo_inverse, constrained, conventional"),
              std::string::npos)
        << e.what();
  }
}

TEST(AllocatorPipeline, SwapRefusalsNameTheReason) {
  AllocatorPipeline alloc(testing::x500());
  alloc.on_wrench(wrench_msg(hover(alloc.model()), 1));
  const char* reason = "";
  EXPECT_EQ(alloc.request_swap("nonesuch", reason), msg::ACK_REJECTED);
  EXPECT_NE(std::string(reason).find("pseudo_inverse, constrained, conventional"),
            std::string::npos)
      << reason;
  EXPECT_EQ(alloc.request_swap("conventional", reason), msg::ACK_REJECTED);
  EXPECT_NE(std::string(reason).find("lateral force"), std::string::npos) << reason;
  // In conventional mode the same swap is fine.
  alloc.on_wrench(wrench_msg(hover(alloc.model()), 2, 4'000'000, msg::CONTROL_MODE_CONVENTIONAL));
  EXPECT_EQ(alloc.request_swap("conventional", reason), msg::ACK_ACCEPTED) << reason;
  const auto& out = alloc.on_wrench(
      wrench_msg(hover(alloc.model()), 3, 4'000'000, msg::CONTROL_MODE_CONVENTIONAL));
  EXPECT_EQ(out.command.allocator, "conventional");
}

// A wrench the two allocators answer differently: beyond the pseudo-inverse's envelope on a
// diagonal, inside the constrained one's.
model::WrenchVector diagonal_push(const AllocationModel& m) {
  model::WrenchVector v = hover(m);
  v(kFx) = v(kFy) = m.mass_kg() * 5.0 / std::sqrt(2.0);
  return v;
}

TEST(AllocatorPipeline, LiveSwapIsBumplessUnderASteadyWrench) {
  const double window_s = 0.05;
  const std::uint64_t period_ns = 4'000'000;  // 250 Hz
  AllocatorPipeline alloc(testing::x500(),
                          {.allocator = "pseudo_inverse", .blend_window_s = window_s});
  const model::WrenchVector v = diagonal_push(alloc.model());
  std::uint64_t k = 0;
  msg::ActuatorCommand before{};
  for (int n = 0; n < 10; ++n) before = alloc.on_wrench(wrench_msg(v, ++k, period_ns)).command;
  EXPECT_TRUE(alloc.on_wrench(wrench_msg(v, ++k, period_ns)).status.saturated);

  // Where the blend must end: the constrained allocator's own answer to v.
  AllocatorPipeline reference(testing::x500(), {.allocator = "constrained"});
  const msg::ActuatorCommand after = reference.on_wrench(wrench_msg(v, 1, period_ns)).command;
  double largest_jump = 0.0;
  for (int i = 0; i < 4; ++i) {
    largest_jump = std::max(largest_jump, std::abs(after.thrust_n[i] - before.thrust_n[i]));
  }
  ASSERT_GT(largest_jump, 0.5) << "the allocators agree; the test would prove nothing";

  const char* reason = "";
  ASSERT_EQ(alloc.request_swap("constrained", reason), msg::ACK_ACCEPTED) << reason;
  const double steps_in_window = window_s * 1e9 / static_cast<double>(period_ns);
  msg::ActuatorCommand last = before;
  int blended = 0;
  for (int n = 0; n < 30; ++n) {
    const auto& out = alloc.on_wrench(wrench_msg(v, ++k, period_ns));
    EXPECT_EQ(out.command.allocator, "constrained") << "not active from the next cycle";
    expect_within_limits(alloc, out.command);
    blended += out.status.blending;
    expect_no_step_beyond_blend(out.command, last, before, after, steps_in_window, n);
    last = out.command;
  }
  EXPECT_NEAR(blended, steps_in_window, 1.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(last.thrust_n[i], after.thrust_n[i], 1e-9);
    EXPECT_NEAR(last.tilt_rad[i], after.tilt_rad[i], 1e-9);
  }
  // Once blended in, the demand is met.
  const auto& settled = alloc.on_wrench(wrench_msg(v, ++k, period_ns));
  for (double f : settled.status.unallocated_force_frd_n) EXPECT_NEAR(f, 0.0, 1e-6);
}

// A lockstep HAL says an unanswered step again; the allocator must give the same answer, not
// run the blend (or the solver) on by one more step.
TEST(AllocatorPipeline, ARepeatedWrenchGetsItsFirstAnswerAgain) {
  const std::uint64_t period_ns = 4'000'000;
  AllocatorPipeline alloc(testing::x500(), {.allocator = "pseudo_inverse", .blend_window_s = 0.05});
  const model::WrenchVector v = diagonal_push(alloc.model());
  std::uint64_t k = 0;
  for (int n = 0; n < 5; ++n) alloc.on_wrench(wrench_msg(v, ++k, period_ns));
  const char* reason = "";
  ASSERT_EQ(alloc.request_swap("constrained", reason), msg::ACK_ACCEPTED) << reason;
  alloc.on_wrench(wrench_msg(v, ++k, period_ns));
  const msg::WrenchSetpoint w = wrench_msg(v, ++k, period_ns);
  const AllocatorPipeline::Output first = alloc.on_wrench(w);
  ASSERT_TRUE(first.status.blending);
  EXPECT_FALSE(first.repeat);
  const AllocatorPipeline::Output again = alloc.on_wrench(w);
  EXPECT_TRUE(again.repeat);
  EXPECT_EQ(again.command.hdr.seq, first.command.hdr.seq);
  EXPECT_EQ(again.status.hdr.seq, first.status.hdr.seq);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(again.command.thrust_n[i], first.command.thrust_n[i]);
    EXPECT_EQ(again.command.tilt_rad[i], first.command.tilt_rad[i]);
  }
  EXPECT_EQ(alloc.repeats(), 1u);
  // The blend went on by one step only: the next wrench continues from the first answer.
  const auto& next = alloc.on_wrench(wrench_msg(v, ++k, period_ns));
  EXPECT_FALSE(next.repeat);
  EXPECT_EQ(next.command.hdr.seq, first.command.hdr.seq + 1);

  // A rejected wrench said again is not rejected twice.
  msg::WrenchSetpoint bad = wrench_msg(v, ++k, period_ns);
  bad.force_frd_n[0] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_NE(alloc.on_wrench(bad).rejected_because, nullptr);
  EXPECT_TRUE(alloc.on_wrench(bad).repeat);
  EXPECT_EQ(alloc.rejected(), 1u);
  EXPECT_EQ(alloc.repeats(), 2u);
}

TEST(AllocatorPipeline, ASecondSwapDuringABlendIsRefused) {
  AllocatorPipeline alloc(testing::x500());
  const model::WrenchVector v = hover(alloc.model());
  alloc.on_wrench(wrench_msg(v, 1));
  const char* reason = "";
  ASSERT_EQ(alloc.request_swap("constrained", reason), msg::ACK_ACCEPTED);
  EXPECT_EQ(alloc.request_swap("pseudo_inverse", reason), msg::ACK_REJECTED);
  alloc.on_wrench(wrench_msg(v, 2));
  EXPECT_TRUE(alloc.blending());
  EXPECT_EQ(alloc.request_swap("pseudo_inverse", reason), msg::ACK_REJECTED);
  for (std::uint64_t k = 3; k < 20; ++k) alloc.on_wrench(wrench_msg(v, k));
  EXPECT_FALSE(alloc.blending());
  EXPECT_EQ(alloc.request_swap("pseudo_inverse", reason), msg::ACK_ACCEPTED) << reason;
}

// A swap accepted under one control mode and overtaken by a mode its allocator refuses is dropped:
// the active allocator goes on as if it had not been asked. Blending out of the refusing allocator
// instead started from its answer (tilts locked, the lateral force dropped), not from the command
// in force, a jump where a swap promises none.
TEST(AllocatorPipeline, ASwapOvertakenByAModeItsAllocatorRefusesIsDroppedWithoutABump) {
  AllocatorPipeline swapped(testing::x500(), {.allocator = "constrained"});
  AllocatorPipeline plain(testing::x500(), {.allocator = "constrained"});
  const model::WrenchVector v = hover(swapped.model());
  model::WrenchVector lateral = v;
  lateral(kFx) = 3.0;
  for (AllocatorPipeline* a : {&swapped, &plain}) {
    a->on_wrench(wrench_msg(v, 1, 4'000'000, msg::CONTROL_MODE_CONVENTIONAL));
  }
  const char* reason = nullptr;
  ASSERT_EQ(swapped.request_swap("conventional", reason), msg::ACK_ACCEPTED) << reason;
  const msg::ActuatorCommand expected = plain.on_wrench(wrench_msg(lateral, 2)).command;
  const auto& out = swapped.on_wrench(wrench_msg(lateral, 2));
  EXPECT_NE(out.fell_back_because, nullptr);
  EXPECT_EQ(out.command.allocator, "constrained");
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(out.command.thrust_n[i], expected.thrust_n[i]) << "rotor " << i;
    EXPECT_DOUBLE_EQ(out.command.tilt_rad[i], expected.tilt_rad[i]) << "rotor " << i;
  }
}

// A swap still blending when the mode changes to one the new allocator refuses: the blend runs
// back to the allocator it was leaving, from the weight it had reached. Falling back from the new
// allocator's own answer, a command that never flew, jumped by most of the difference at once.
TEST(AllocatorPipeline, AModeTheNewAllocatorRefusesDuringABlendRunsTheBlendBack) {
  // Leaving the pseudo-inverse (the fallback itself) and leaving the constrained allocator (the
  // fallback would be a third one, blended in from conventional's answer).
  for (const char* from : {"pseudo_inverse", "constrained"}) {
    SCOPED_TRACE(from);
    const double window_s = 0.05;
    const std::uint64_t period_ns = 4'000'000;
    AllocatorPipeline alloc(testing::x500(), {.allocator = from, .blend_window_s = window_s});
    model::WrenchVector v = hover(alloc.model());
    v(kTauZ) = 0.3;
    std::uint64_t k = 0;
    msg::ActuatorCommand last{};
    for (int n = 0; n < 5; ++n)
      last = alloc.on_wrench(wrench_msg(v, ++k, period_ns, msg::CONTROL_MODE_CONVENTIONAL)).command;
    const msg::ActuatorCommand first = last;
    AllocatorPipeline reference(testing::x500(), {.allocator = "conventional"});
    const msg::ActuatorCommand conv =
        reference.on_wrench(wrench_msg(v, 1, period_ns, msg::CONTROL_MODE_CONVENTIONAL)).command;
    double largest = 0.0;
    for (int i = 0; i < 4; ++i)
      largest = std::max(largest, std::abs(first.tilt_rad[i] - conv.tilt_rad[i]));
    ASSERT_GT(largest, 0.01) << "the allocators agree; the test would prove nothing";

    const char* reason = "";
    ASSERT_EQ(alloc.request_swap("conventional", reason), msg::ACK_ACCEPTED) << reason;
    const double steps_in_window = window_s * 1e9 / static_cast<double>(period_ns);
    for (int n = 0; n < 30; ++n) {
      // Two blended steps towards conventional, then the controller switches to omni.
      const std::uint8_t mode = n < 2 ? msg::CONTROL_MODE_CONVENTIONAL : msg::CONTROL_MODE_OMNI;
      const auto& out = alloc.on_wrench(wrench_msg(v, ++k, period_ns, mode));
      if (n == 2) {
        EXPECT_NE(out.fell_back_because, nullptr);
      }
      expect_within_limits(alloc, out.command);
      expect_no_step_beyond_blend(out.command, last, first, conv, steps_in_window, n);
      last = out.command;
    }
    EXPECT_EQ(last.allocator, from);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(last.thrust_n[i], first.thrust_n[i], 1e-9);
      EXPECT_NEAR(last.tilt_rad[i], first.tilt_rad[i], 1e-9);
    }
  }
}

// A wrench on another clock that fails its checks is refused like any bad wrench, and starts
// nothing over: the blend under way, and the stream's stamp order, go on.
TEST(AllocatorPipeline, ABadWrenchOnAnotherClockRestartsNothing) {
  AllocatorPipeline alloc(testing::x500(), {.allocator = "pseudo_inverse", .blend_window_s = 0.05});
  model::WrenchVector v = hover(alloc.model());
  v(kFx) = 2.0;
  std::uint64_t k = 0;
  for (int n = 0; n < 5; ++n) alloc.on_wrench(wrench_msg(v, ++k));
  const char* reason = "";
  ASSERT_EQ(alloc.request_swap("constrained", reason), msg::ACK_ACCEPTED) << reason;
  alloc.on_wrench(wrench_msg(v, ++k));
  ASSERT_TRUE(alloc.on_wrench(wrench_msg(v, ++k)).status.blending);
  msg::WrenchSetpoint other = wrench_msg(v, ++k);
  other.hdr.clock_id = 8;
  other.force_frd_n[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(alloc.on_wrench(other).rejected_because, nullptr);
  const auto& next = alloc.on_wrench(wrench_msg(v, ++k));
  EXPECT_EQ(next.rejected_because, nullptr);
  EXPECT_TRUE(next.status.blending) << "the blend goes on";
  EXPECT_NE(alloc.on_wrench(wrench_msg(v, k - 3)).rejected_because, nullptr)
      << "and the stamp order with it";
}

TEST(AllocatorPipeline, OmniWrenchesMakeConventionalFallBackToThePseudoInverse) {
  AllocatorPipeline alloc(testing::x500(), {.allocator = "conventional"});
  const model::WrenchVector v = hover(alloc.model());
  alloc.on_wrench(wrench_msg(v, 1, 4'000'000, msg::CONTROL_MODE_CONVENTIONAL));
  const auto& out = alloc.on_wrench(wrench_msg(v, 2, 4'000'000, msg::CONTROL_MODE_OMNI));
  EXPECT_NE(out.fell_back_because, nullptr);
  EXPECT_EQ(out.command.allocator, "pseudo_inverse");
}

TEST(AllocatorPipeline, BadWrenchesHoldTheLastGoodCommandThenGoUnanswered) {
  AllocatorPipeline alloc(testing::x500());
  std::uint64_t k = 0;
  model::WrenchVector v = hover(alloc.model());
  v(kTauX) = 0.2;
  const msg::ActuatorCommand good = alloc.on_wrench(wrench_msg(v, ++k)).command;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const model::WrenchVector bad[] = {
      model::WrenchVector::Constant(nan),
      (model::WrenchVector() << 0, 0, 0, inf, 0, -20).finished(),
      (model::WrenchVector() << 0, 0, 0, 0, 0, -1e9).finished(),
      (model::WrenchVector() << 1e7, 0, 0, 0, 0, -20).finished(),
  };
  std::uint64_t rejected = 0;
  for (const auto& b : bad) {
    const auto& out = alloc.on_wrench(wrench_msg(b, ++k));
    EXPECT_NE(out.rejected_because, nullptr) << b.transpose();
    EXPECT_EQ(out.status.rejected_inputs, ++rejected);
    EXPECT_TRUE(out.command.armed);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(out.command.thrust_n[i], good.thrust_n[i]);
      EXPECT_EQ(out.command.tilt_rad[i], good.tilt_rad[i]);
    }
    EXPECT_EQ(out.command.hdr.origin_ns, k * 4'000'000);
  }
  msg::WrenchSetpoint enum_bad = wrench_msg(v, ++k);
  enum_bad.control_mode = 9;
  EXPECT_NE(alloc.on_wrench(enum_bad).rejected_because, nullptr);
  EXPECT_EQ(alloc.on_wrench(wrench_msg(v, ++k)).rejected_because, nullptr);
  msg::WrenchSetpoint back = wrench_msg(v, k - 1);
  EXPECT_NE(alloc.on_wrench(back).rejected_because, nullptr);
  EXPECT_EQ(alloc.rejected(), rejected + 2);

  // A controller that keeps sending garbage is held for the bound, then not answered until a good
  // wrench comes: the HAL's watchdog lands the vehicle, where motors stopped would drop it.
  ASSERT_EQ(alloc.on_wrench(wrench_msg(v, ++k)).rejected_because, nullptr);
  for (int n = 1; n <= AllocatorPipeline::kHoldRejected; ++n) {
    const auto& out = alloc.on_wrench(wrench_msg(bad[0], ++k));
    ASSERT_TRUE(out.answer) << "wrench " << n;
    ASSERT_TRUE(out.command.armed);
  }
  // However many: no count can say the HAL has taken over.
  for (int n = 1; n <= 2000; ++n) {
    ASSERT_FALSE(alloc.on_wrench(wrench_msg(bad[0], ++k)).answer) << "wrench " << n;
  }
  // Good wrenches end it: after more than a second of stamps without one taken, as soon as
  // msg::StampOrder takes the jump (the ones before are refused, and still not answered).
  for (int n = 1; n < msg::StampOrder::kConfirmations; ++n) {
    const auto& out = alloc.on_wrench(wrench_msg(v, ++k));
    EXPECT_FALSE(out.answer);
    EXPECT_STREQ(out.rejected_because, "stamp jumped too far ahead of the one before");
  }
  const auto& recovered = alloc.on_wrench(wrench_msg(v, ++k));
  EXPECT_TRUE(recovered.answer);
  EXPECT_EQ(recovered.rejected_because, nullptr);
  EXPECT_TRUE(recovered.command.armed);
}

// Disarmed, a bad wrench is answered with the motors-safe state however many come.
TEST(AllocatorPipeline, DisarmedEveryBadWrenchIsAnsweredMotorsSafe) {
  AllocatorPipeline alloc(testing::x500());
  model::WrenchVector nan = model::WrenchVector::Zero();
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  for (std::uint64_t k = 1; k <= 3 * AllocatorPipeline::kHoldRejected; ++k) {
    msg::WrenchSetpoint w = wrench_msg(nan, k);
    w.armed = false;
    w.status = msg::WRENCH_DISARMED;
    const auto& out = alloc.on_wrench(w);
    ASSERT_TRUE(out.answer) << "wrench " << k;
    ASSERT_TRUE(motors_safe(out.command));
  }
}

// One wrench stamped far in the future is held like any bad wrench, not taken as the stream's
// new time: every later wrench would then look old, and after kHoldRejected of them the motors
// would stop in flight.
TEST(AllocatorPipeline, OneWrenchFromTheFarFutureIsRefusedAndTheNextOnesFlown) {
  AllocatorPipeline alloc(testing::x500());
  std::uint64_t k = 0;
  const model::WrenchVector v = hover(alloc.model());
  ASSERT_EQ(alloc.on_wrench(wrench_msg(v, ++k)).rejected_because, nullptr);
  msg::WrenchSetpoint future = wrench_msg(v, ++k);
  future.hdr.stamp_ns = 1'000'000'000'000'000'000ULL;
  const auto& held = alloc.on_wrench(future);
  ASSERT_NE(held.rejected_because, nullptr);
  EXPECT_STREQ(held.rejected_because, "stamp jumped too far ahead of the one before");
  EXPECT_TRUE(held.command.armed);
  for (int n = 0; n <= 2 * AllocatorPipeline::kHoldRejected; ++n) {
    const auto& out = alloc.on_wrench(wrench_msg(v, ++k));
    ASSERT_EQ(out.rejected_because, nullptr) << "wrench " << k << ": " << out.rejected_because;
    ASSERT_TRUE(out.command.armed);
  }
  EXPECT_EQ(alloc.rejected(), 1u);
}

TEST(AllocatorPipeline, ANewClockStartsTheStreamOver) {
  AllocatorPipeline alloc(testing::x500());
  alloc.on_wrench(wrench_msg(hover(alloc.model()), 100));
  msg::WrenchSetpoint w = wrench_msg(hover(alloc.model()), 1);
  w.hdr.clock_id = 8;
  EXPECT_EQ(alloc.on_wrench(w).rejected_because, nullptr);
}

// A second controller started beside the flying one answers the same states, disarmed: its zero
// wrenches, allocated between the flying one's, had the HAL cut the motors of a hovering vehicle.
msg::WrenchSetpoint from(msg::WrenchSetpoint w, std::uint32_t source) {
  w.source_id = source;
  return w;
}

msg::WrenchSetpoint disarmed(msg::WrenchSetpoint w) {
  for (int a = 0; a < 3; ++a) w.force_frd_n[a] = w.torque_frd_nm[a] = 0.0;
  w.armed = false;
  w.status = msg::WRENCH_DISARMED;
  return w;
}

TEST(AllocatorPipeline, ASecondControllersWrenchesAreRefusedAndTheFlyingOnesFlown) {
  AllocatorPipeline alloc(testing::x500());
  const model::WrenchVector v = hover(alloc.model());
  std::uint64_t k = 0;
  const msg::ActuatorCommand flying = alloc.on_wrench(from(wrench_msg(v, ++k), 11)).command;
  ASSERT_TRUE(flying.armed);
  EXPECT_EQ(alloc.followed_source(), 11u);
  // A second for every state, for 2 s of stamps, in either order.
  for (int n = 0; n < 500; ++n) {
    const msg::WrenchSetpoint mine = from(wrench_msg(v, ++k), 11);
    const msg::WrenchSetpoint other = from(disarmed(mine), 22);
    for (int i = 0; i < 2; ++i) {
      const bool other_first = (n % 2) == i;
      const auto& out = alloc.on_wrench(other_first ? other : mine);
      if (other_first) {
        ASSERT_TRUE(out.other_source) << n;
        ASSERT_NE(out.rejected_because, nullptr);
        ASSERT_FALSE(out.answer) << "in real time the HAL is to get the flying one's answer";
      } else {
        ASSERT_FALSE(out.other_source) << n;
        ASSERT_EQ(out.rejected_because, nullptr) << n << ": " << out.rejected_because;
        ASSERT_TRUE(out.answer);
        ASSERT_TRUE(out.command.armed) << n;
        for (int r = 0; r < 4; ++r) ASSERT_NEAR(out.command.thrust_n[r], flying.thrust_n[r], 1e-9);
      }
    }
  }
  EXPECT_EQ(alloc.other_source(), 500u);
  EXPECT_EQ(alloc.rejected(), 500u);
  EXPECT_EQ(alloc.followed_source(), 11u);
}

// In lockstep the HAL flies the first answer to its step: the other's wrench, answered, could come
// first, and which one did would be timing, not the seed. Only once the followed controller has
// missed a step (a controller swapped in, the HAL saying its step again) is the other answered,
// so that the HAL keeps stepping.
TEST(AllocatorPipeline,
     InLockstepASecondControllersWrenchIsAnsweredOnlyOnceTheFollowedOneMissedAStep) {
  AllocatorPipeline alloc(testing::x500(), {.lockstep = true});
  const model::WrenchVector v = hover(alloc.model());
  std::uint64_t k = 0;
  alloc.on_wrench(from(wrench_msg(v, ++k), 11));
  for (int n = 0; n < 100; ++n) {
    const msg::WrenchSetpoint mine = from(wrench_msg(v, ++k), 11);
    const msg::WrenchSetpoint other = from(disarmed(mine), 22);
    if (n % 2 == 0) {
      ASSERT_FALSE(alloc.on_wrench(other).answer) << n;
    }
    ASSERT_TRUE(alloc.on_wrench(mine).answer) << n;
    if (n % 2 == 1) {
      ASSERT_FALSE(alloc.on_wrench(other).answer) << n;
    }
  }
  const msg::WrenchSetpoint mine = from(wrench_msg(v, ++k), 11);
  const msg::ActuatorCommand flying = alloc.on_wrench(mine).command;
  // The followed controller falls silent. The other's wrench for the next step is not answered,
  // nor when the HAL says that step again (every few ms, the followed one may still come); once
  // the HAL has given the step up, the other's wrench for the step after is.
  const msg::WrenchSetpoint unanswered = from(disarmed(wrench_msg(v, ++k)), 22);
  EXPECT_FALSE(alloc.on_wrench(unanswered).answer);
  EXPECT_FALSE(alloc.on_wrench(unanswered).answer) << "said again";
  const msg::WrenchSetpoint other = from(disarmed(wrench_msg(v, ++k)), 22);
  const auto& out = alloc.on_wrench(other);
  EXPECT_TRUE(out.other_source);
  ASSERT_TRUE(out.answer) << "a lockstep HAL waits for an answer to every step";
  EXPECT_TRUE(out.command.armed) << "the command in force, within the rejected wrenches' bound";
  for (int r = 0; r < 4; ++r) EXPECT_EQ(out.command.thrust_n[r], flying.thrust_n[r]);
  EXPECT_EQ(out.command.hdr.origin_ns, other.hdr.origin_ns);
  EXPECT_EQ(out.command.hdr.seq, flying.hdr.seq + 1) << "an answer of the allocator's own";
  EXPECT_EQ(alloc.other_source(), 103u);
  EXPECT_EQ(alloc.followed_source(), 11u);
  // The followed controller's last wrench said again still gets its own first answer.
  const auto& again = alloc.on_wrench(mine);
  EXPECT_TRUE(again.repeat);
  EXPECT_FALSE(again.other_source);
  EXPECT_EQ(again.command.hdr.seq, flying.hdr.seq);
}

// A controller restarted by the launcher after the first one fell silent: its run is long and
// wide enough, and it is followed from the wrench that completes it.
TEST(AllocatorPipeline, AControllerThatTookOverFromASilentOneIsFollowed) {
  AllocatorPipeline alloc(testing::x500());
  const model::WrenchVector v = hover(alloc.model());
  const std::uint64_t period_ns = 1'000'000;
  std::uint64_t k = 0;
  for (int n = 0; n < 10; ++n) alloc.on_wrench(from(wrench_msg(v, ++k, period_ns), 11));
  // A burst of the other's, 30 in 30 ms, then the first again: too narrow to be a takeover.
  for (int n = 0; n < 30; ++n) {
    ASSERT_TRUE(alloc.on_wrench(from(wrench_msg(v, ++k, period_ns), 22)).other_source);
  }
  EXPECT_FALSE(alloc.on_wrench(from(wrench_msg(v, ++k, period_ns), 11)).other_source);
  const std::uint64_t first = k + 1;
  int refused = 0;
  while (alloc.on_wrench(from(disarmed(wrench_msg(v, ++k, period_ns)), 22)).other_source) {
    ASSERT_LT(++refused, 1000);
  }
  EXPECT_EQ((k - first) * period_ns, AllocatorPipeline::kSourceTakeoverSpanNs)
      << "taken at the first wrench 250 ms after the run's first";
  EXPECT_EQ(alloc.followed_source(), 22u);
  const auto& next = alloc.on_wrench(from(disarmed(wrench_msg(v, ++k, period_ns)), 22));
  EXPECT_FALSE(next.other_source);
  EXPECT_TRUE(next.answer);
  EXPECT_FALSE(next.command.armed);
  EXPECT_TRUE(alloc.on_wrench(from(wrench_msg(v, ++k, period_ns), 11)).other_source)
      << "and the first one, speaking again, is now the second";
}

// And no allocator of the registry answers anything its own clamp had to make finite: the
// pipeline would take that for a fault (allocator_fault_test.cpp).
TEST(AllocatorPipeline, EveryCommandIsWithinLimitsWhateverTheWrench) {
  for (const char* name : {"pseudo_inverse", "constrained", "conventional"}) {
    const std::uint8_t mode = std::string(name) == "conventional" ? msg::CONTROL_MODE_CONVENTIONAL
                                                                  : msg::CONTROL_MODE_OMNI;
    AllocatorPipeline alloc(testing::x500(), {.allocator = name});
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    std::uniform_int_distribution<int> exp10(-3, 4);
    for (std::uint64_t k = 1; k <= 2000; ++k) {
      model::WrenchVector v;
      for (int a = 0; a < 6; ++a) v(a) = d(rng) * std::pow(10.0, exp10(rng));
      if (k % 97 == 0) v(static_cast<int>(k % 6)) = std::numeric_limits<double>::quiet_NaN();
      if (k % 101 == 0) v.setZero();  // every rotor at zero thrust: no tilt to be had
      const auto& out = alloc.on_wrench(wrench_msg(v, k, 4'000'000, mode));
      expect_within_limits(alloc, out.command);
      ASSERT_EQ(out.faulty_answer, nullptr) << name << " at wrench " << k;
    }
    EXPECT_EQ(alloc.active_allocator(), name);
  }
}

TEST(AllocatorPipeline, EveryAllocatorWorksUnchangedOnTheHexarotor) {
  const model::VehicleSpec hexa = testing::hexa();
  for (const char* name : {"pseudo_inverse", "constrained", "conventional"}) {
    AllocatorPipeline alloc(hexa, {.allocator = name});
    const std::uint8_t mode = std::string(name) == "conventional" ? msg::CONTROL_MODE_CONVENTIONAL
                                                                  : msg::CONTROL_MODE_OMNI;
    model::WrenchVector v = hover(alloc.model());
    v(kTauX) = 0.3;
    v(kTauY) = -0.2;
    v(kTauZ) = 0.05;
    if (mode == msg::CONTROL_MODE_OMNI) v(kFx) = 2.0;
    const auto& out = alloc.on_wrench(wrench_msg(v, 1, 4'000'000, mode));
    EXPECT_EQ(out.command.rotor_count, 6) << name;
    EXPECT_EQ(out.command.allocator, name);
    expect_within_limits(alloc, out.command);
    for (double f : out.status.unallocated_force_frd_n) EXPECT_NEAR(f, 0.0, 1e-6) << name;
    for (double t : out.status.unallocated_torque_frd_nm) EXPECT_NEAR(t, 0.0, 1e-6) << name;
    if (mode == msg::CONTROL_MODE_CONVENTIONAL) {
      for (int i = 0; i < 6; ++i) EXPECT_EQ(out.command.tilt_rad[i], 0.0);
    }
  }
}

}  // namespace
}  // namespace omni::allocator
