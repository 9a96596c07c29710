// The HAL's last line of defence: only finite, in-range commands for the
// right vehicle and clock reach the actuators; lockstep pairing and the
// real-time watchdog decide when the HAL stops trusting the graph.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni/hal_sim/actuator_command_gate.hpp"
#include "omni/hal_sim/step_pairing.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::hal_sim {
namespace {

using namespace std::chrono_literals;
using Verdict = ActuatorCommandGate::Verdict;
// The HAL's own time in these tests: every origin they offer is of a sample it already took.
constexpr std::uint64_t kNow = 1'000'000'000'000;

model::VehicleSpec x500() {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) +
                                  "/deploy/vehicles/x500-gimbal.yaml");
}

msg::ActuatorCommand hover(std::uint64_t origin_ns, std::uint32_t clock = 5) {
  msg::ActuatorCommand c;
  c.hdr = {origin_ns, origin_ns, 1, clock};
  c.rotor_count = 4;
  c.armed = true;
  for (int i = 0; i < 4; ++i) {
    c.thrust_n[i] = 5.0;
    c.speed_rad_s[i] = std::sqrt(5.0 / 8.54858e-6);
    c.tilt_rad[i] = 0.1;
  }
  return c;
}

TEST(ActuatorCommandGate, AcceptsAnInRangeCommandAndHoldsIt) {
  ActuatorCommandGate gate(x500());
  EXPECT_FALSE(gate.has_command());
  EXPECT_EQ(gate.offer(hover(100), 5, kNow), Verdict::kAccepted);
  EXPECT_TRUE(gate.has_command());
  EXPECT_EQ(gate.in_force().thrust_n[2], 5.0);
  EXPECT_EQ(gate.rejected(), 0u);
}

TEST(ActuatorCommandGate, RejectsNanInfAndOutOfRangeKeepingTheLastGoodOne) {
  ActuatorCommandGate gate(x500());
  ASSERT_EQ(gate.offer(hover(100), 5, kNow), Verdict::kAccepted);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    void (*spoil)(msg::ActuatorCommand&, double);
    double value;
    Verdict expected;
  };
  const Case cases[] = {
      {"thrust_n[1]", [](msg::ActuatorCommand& c, double v) { c.thrust_n[1] = v; }, nan,
       Verdict::kNotFinite},
      {"tilt_rad[3]", [](msg::ActuatorCommand& c, double v) { c.tilt_rad[3] = v; }, inf,
       Verdict::kNotFinite},
      {"speed_rad_s[0]", [](msg::ActuatorCommand& c, double v) { c.speed_rad_s[0] = v; }, -inf,
       Verdict::kNotFinite},
      {"thrust_n[2]", [](msg::ActuatorCommand& c, double v) { c.thrust_n[2] = v; }, 13.5,
       Verdict::kOutOfRange},
      {"thrust_n[0]", [](msg::ActuatorCommand& c, double v) { c.thrust_n[0] = v; }, -0.1,
       Verdict::kOutOfRange},
      {"tilt_rad[1]", [](msg::ActuatorCommand& c, double v) { c.tilt_rad[1] = v; }, 0.8,
       Verdict::kOutOfRange},
      {"speed_rad_s[3]", [](msg::ActuatorCommand& c, double v) { c.speed_rad_s[3] = v; }, 2000,
       Verdict::kOutOfRange},
  };
  std::uint64_t t = 200;
  for (const Case& k : cases) {
    msg::ActuatorCommand bad = hover(t++);
    k.spoil(bad, k.value);
    EXPECT_EQ(gate.offer(bad, 5, kNow), k.expected) << k.field;
    EXPECT_NE(gate.last_reason().find(k.field), std::string::npos) << gate.last_reason();
    EXPECT_EQ(gate.in_force().hdr.origin_ns, 100u) << "the last good command must stay";
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::isfinite(gate.in_force().thrust_n[i]));
      EXPECT_TRUE(std::isfinite(gate.in_force().tilt_rad[i]));
    }
  }
  EXPECT_EQ(gate.rejected(), std::size(cases));
}

TEST(ActuatorCommandGate, RejectsTheWrongRotorCountClockOrAStampGoingBack) {
  ActuatorCommandGate gate(x500());
  msg::ActuatorCommand hexa = hover(100);
  hexa.rotor_count = 6;
  EXPECT_EQ(gate.offer(hexa, 5, kNow), Verdict::kWrongRotorCount);
  EXPECT_NE(gate.last_reason().find("rotor_count 6"), std::string::npos);
  EXPECT_EQ(gate.offer(hover(100, 4), 5, kNow), Verdict::kWrongClock);
  ASSERT_EQ(gate.offer(hover(300), 5, kNow), Verdict::kAccepted);
  EXPECT_EQ(gate.offer(hover(200), 5, kNow), Verdict::kStampWentBack);
  EXPECT_EQ(gate.offer(hover(300), 5, kNow), Verdict::kAccepted) << "the same step twice is fine";
  EXPECT_EQ(gate.rejected(), 3u);
}

// One command stamped far in the future must not make every later command look old: the HAL
// would hold it as the command in force, and its watchdog would never find it stale.
TEST(ActuatorCommandGate, OneCommandFromTheFarFutureIsRefusedAndTheNextOnesTaken) {
  ActuatorCommandGate gate(x500());
  ASSERT_EQ(gate.offer(hover(1'000'000), 5, kNow), Verdict::kAccepted);
  // A HAL whose own time is that far on: the jump is what is refused.
  EXPECT_EQ(gate.offer(hover(1'000'000'000'000'000'000ULL), 5, ~0ULL), Verdict::kStampJumpedAhead);
  EXPECT_NE(gate.last_reason().find("more than 1 s after"), std::string::npos)
      << gate.last_reason();
  EXPECT_EQ(gate.in_force().hdr.origin_ns, 1'000'000u);
  EXPECT_EQ(gate.offer(hover(2'000'000), 5, kNow), Verdict::kAccepted);
  EXPECT_EQ(gate.offer(hover(3'000'000), 5, kNow), Verdict::kAccepted);
  EXPECT_EQ(gate.rejected(), 1u);
}

// After a reset (an arm) any origin may start the stream, but not one from after the HAL's own
// time: taken in force, the watchdog would count its age from the future and never trip, and every
// real command would look older than it.
TEST(ActuatorCommandGate, ACommandAnsweringASampleNotYetTakenIsRefused) {
  ActuatorCommandGate gate(x500());
  gate.reset();
  EXPECT_EQ(gate.offer(hover(kNow + 1), 5, kNow), Verdict::kStampFromTheFuture);
  EXPECT_NE(gate.last_reason().find("after the HAL's time"), std::string::npos)
      << gate.last_reason();
  EXPECT_FALSE(gate.has_command());
  EXPECT_EQ(gate.offer(hover(kNow - 1'000'000), 5, kNow), Verdict::kAccepted);
  EXPECT_EQ(gate.offer(hover(kNow + 900'000'000), 5, kNow), Verdict::kStampFromTheFuture)
      << "within the 1 s a jump may take, still ahead of the HAL";
  EXPECT_EQ(gate.offer(hover(kNow), 5, kNow), Verdict::kAccepted) << "the newest sample itself";
  EXPECT_EQ(gate.rejected(), 2u);
}

TEST(ActuatorCommandGate, ResetStopsTheMotors) {
  ActuatorCommandGate gate(x500());
  ASSERT_EQ(gate.offer(hover(100), 5, kNow), Verdict::kAccepted);
  gate.reset();
  EXPECT_FALSE(gate.has_command());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(gate.in_force().thrust_n[i], 0.0);
  EXPECT_EQ(gate.offer(hover(50), 5, kNow), Verdict::kAccepted) << "a new clock may start lower";
}

TEST(StepPairing, AnswersOnlyTheAwaitedStep) {
  StepPairing p(200ms, 3);
  const auto t0 = StepPairing::WallClock::now();
  p.await(1000, t0);
  EXPECT_EQ(p.poll(t0), StepPairing::State::kWaiting);
  EXPECT_FALSE(p.answer(999)) << "a late answer to an earlier step";
  EXPECT_TRUE(p.answer(1000));
  EXPECT_EQ(p.poll(t0 + 1s), StepPairing::State::kAnswered);
  EXPECT_EQ(p.missed(), 0u);
}

TEST(StepPairing, ATimeoutIsOneMissAndConsecutiveMissesCallTheFallback) {
  StepPairing p(200ms, 3);
  auto t = StepPairing::WallClock::now();
  for (int k = 1; k <= 3; ++k) {
    p.await(static_cast<std::uint64_t>(k), t);
    EXPECT_EQ(p.poll(t + 199ms), StepPairing::State::kWaiting);
    EXPECT_EQ(p.poll(t + 200ms), StepPairing::State::kMissed);
    EXPECT_EQ(p.poll(t + 300ms), StepPairing::State::kIdle) << "a miss is reported once";
    EXPECT_EQ(p.fallback_due(), k == 3);
    t += 300ms;
  }
  EXPECT_EQ(p.missed(), 3u);
  p.await(10, t);
  EXPECT_TRUE(p.answer(10));
  EXPECT_EQ(p.consecutive_missed(), 0u);
  EXPECT_FALSE(p.fallback_due());
  EXPECT_EQ(p.missed(), 3u);
}

TEST(CommandWatchdog, TripsWhenTheNewestCommandIsOlderThanTheLimitInDataTime) {
  CommandWatchdog w(50ms);
  EXPECT_FALSE(w.stale(1'000'000'000)) << "nothing heard yet is not stale";
  w.on_command(1'000'000'000);
  EXPECT_FALSE(w.stale(1'050'000'000));
  EXPECT_TRUE(w.stale(1'050'000'001));
  w.on_command(1'060'000'000);
  EXPECT_FALSE(w.stale(1'070'000'000));
}

TEST(CommandWatchdog, AnExcusedStretchMovesTheLimitAndALateOldAnswerKeepsIt) {
  CommandWatchdog w(50ms);
  w.excuse(40'000'000);
  EXPECT_FALSE(w.stale(2'000'000'000)) << "nothing heard yet: no excuse to take";
  w.on_command(1'000'000'000);
  w.excuse(40'000'000);
  EXPECT_FALSE(w.stale(1'090'000'000));
  EXPECT_TRUE(w.stale(1'090'000'001));
  w.on_command(1'010'000'000);  // answers a sample from before the stall
  EXPECT_FALSE(w.stale(1'090'000'000));
  w.reset();
  w.on_command(1'020'000'000);  // older than the excused reference: only a reset takes it
  EXPECT_TRUE(w.stale(1'070'000'001)) << "a reset drops the excuse";
}

TEST(CommandWatchdog, ExcusesAddUpToOneLimitBetweenAnswers) {
  CommandWatchdog w(50ms);
  w.on_command(1'000'000'000);
  w.excuse(30'000'000);
  w.excuse(30'000'000);  // only 20 of these are left
  EXPECT_FALSE(w.stale(1'100'000'000));
  EXPECT_TRUE(w.stale(1'100'000'001));
  w.on_command(1'200'000'000);  // a new answer: a whole limit of excuse again
  w.excuse(50'000'000);
  EXPECT_FALSE(w.stale(1'300'000'000));
  EXPECT_TRUE(w.stale(1'300'000'001));
}

}  // namespace
}  // namespace omni::hal_sim
