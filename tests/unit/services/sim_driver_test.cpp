// When the simulation steps: on each answer in lockstep, on the wall clock in real time.
#include "omni/hal_sim/sim_driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "omni/model/vehicle.hpp"

namespace omni::hal_sim {
namespace {

using namespace std::chrono_literals;
using WallClock = SimDriver::WallClock;

struct Recorder : SimDriver::Sink {
  std::vector<std::uint64_t> imu_stamps;
  int publishes = 0;
  void publish(const SimHal::Outputs& out) override {
    ++publishes;
    if (out.imu_due) imu_stamps.push_back(out.imu.hdr.stamp_ns);
  }
  std::vector<std::uint64_t> repeated_imu_stamps;
  std::uint32_t repeated_poses = 0;
  void repeat(const SimHal::Outputs& out) override {
    repeated_poses += out.mocap_count;
    if (out.imu_due) repeated_imu_stamps.push_back(out.imu.hdr.stamp_ns);
  }
};

struct Rig {
  model::VehicleSpec vehicle =
      model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) + "/deploy/vehicles/x500-gimbal.yaml");
  SimHalOptions hal_options;
  std::unique_ptr<SimHal> hal;
  Recorder sink;
  std::unique_ptr<SimDriver> driver;
  WallClock::time_point t0 = WallClock::now();

  Rig(bool lockstep, double imu_rate_hz = 1000.0,
      std::chrono::nanoseconds step_timeout = std::chrono::milliseconds(200),
      std::chrono::nanoseconds stall_excused_from = std::chrono::milliseconds(20)) {
    hal_options.lockstep = lockstep;
    hal_options.scenario.imu.rate_hz = imu_rate_hz;
    hal = std::make_unique<SimHal>(vehicle, hal_options);
    SimDriver::Options o;
    o.lockstep = lockstep;
    o.step_timeout = step_timeout;
    o.stall_excused_from = stall_excused_from;
    driver = std::make_unique<SimDriver>(*hal, sink, o);
    driver->start(t0);
  }
  msg::ActuatorCommand answer_to(std::uint64_t stamp) const {
    msg::ActuatorCommand c;
    c.hdr = {stamp, stamp, 1, hal->clock_id()};
    c.rotor_count = 4;
    return c;
  }
};

TEST(SimDriver, LockstepStepsOnlyWhenTheAwaitedStepIsAnswered) {
  Rig r(true);
  ASSERT_EQ(r.sink.imu_stamps.size(), 1u);
  EXPECT_TRUE(r.driver->awaiting());
  r.driver->on_tick(r.t0 + 100ms);  // within the timeout: nothing moves
  EXPECT_EQ(r.driver->steps(), 0u);
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back() + 1), r.t0);  // not it
  EXPECT_EQ(r.driver->steps(), 0u);
  for (int k = 0; k < 10; ++k) {
    r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0);
  }
  EXPECT_EQ(r.driver->steps(), 10u);
  EXPECT_EQ(r.sink.imu_stamps.size(), 11u);
  EXPECT_EQ(r.sink.imu_stamps[10] - r.sink.imu_stamps[0], 10'000'000u);
}

TEST(SimDriver, BeforeAnyAnswerATimeoutResendsTheFirstStep) {
  Rig r(true);
  r.driver->on_tick(r.t0 + 250ms);
  r.driver->on_tick(r.t0 + 500ms);
  EXPECT_EQ(r.driver->steps(), 0u);
  EXPECT_EQ(r.driver->repeats(), 2u);
  ASSERT_EQ(r.sink.imu_stamps.size(), 3u);
  EXPECT_EQ(r.sink.imu_stamps[2], r.sink.imu_stamps[0]);
  EXPECT_EQ(r.hal->status().missed_steps, 0u);
}

// omni-fly's 2 s step timeout must not cost a start 2 s per repeat; after the first answer a
// step waits the whole timeout.
TEST(SimDriver, TheFirstStepIsSaidAgainSoonerThanALongStepTimeout) {
  Rig r(true, 1000.0, 2s);
  r.driver->on_tick(r.t0 + 260ms);
  EXPECT_EQ(r.driver->repeats(), 1u);
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0 + 300ms);
  EXPECT_EQ(r.driver->steps(), 1u);
  r.driver->on_tick(r.t0 + 1000ms);
  EXPECT_EQ(r.hal->status().missed_steps, 0u);
  r.driver->on_tick(r.t0 + 2310ms);
  EXPECT_EQ(r.hal->status().missed_steps, 1u);
  EXPECT_EQ(r.driver->repeats(), 1u);
}

// A refused answer moves lockstep time on like a good one, so a pipeline answering only with
// garbage is as dead as a silent one: as many refused answers in a row as missed steps start the
// fallback, and a good answer between them starts the count over. A refused command that answers
// no awaited step (a stray one) is not counted.
TEST(SimDriver, InLockstepRefusedAnswersInARowStartTheFallbackToo) {
  Rig r(true);
  std::string reason;
  msg::Command arm{};
  arm.kind = msg::CMD_ARM;
  ASSERT_EQ(r.hal->on_command(arm, reason), msg::ACK_ACCEPTED) << reason;
  const auto answer = [&](bool good, std::uint64_t offset = 0) {
    msg::ActuatorCommand c = r.answer_to(r.sink.imu_stamps.back() + offset);
    c.armed = true;
    for (int i = 0; i < 4; ++i) c.thrust_n[i] = 1.3 * r.vehicle.hover_thrust_n();
    if (!good) c.thrust_n[1] = std::nan("");
    r.driver->on_actuator_command(c, r.t0);
  };
  for (int k = 0; k < 1500; ++k) answer(true);
  ASSERT_FALSE(r.hal->core().ground().on_ground);
  for (int k = 0; k < 4; ++k) answer(false);
  answer(true);
  for (int k = 0; k < 4; ++k) answer(false);
  for (int k = 0; k < 3; ++k) answer(false, 1);  // no awaited step's answer
  EXPECT_FALSE(r.hal->fallback_engaged());
  answer(false);
  EXPECT_TRUE(r.hal->fallback_engaged());
  EXPECT_EQ(r.hal->status().missed_steps, 0u) << "every step was answered";
}

// A pipeline slower than the step timeout misses every step, and each late answer arrives while
// the HAL awaits the next one. The gate takes it (it is newer than the command in force), but it
// answers no awaited step, so it must not start the count of misses over: otherwise the fallback
// would never come, and the vehicle would fly each step on the one before's command.
TEST(SimDriver, InLockstepLateAnswersToMissedStepsDoNotHoldTheFallbackOff) {
  Rig r(true);
  std::string reason;
  msg::Command arm{};
  arm.kind = msg::CMD_ARM;
  ASSERT_EQ(r.hal->on_command(arm, reason), msg::ACK_ACCEPTED) << reason;
  const auto command_for = [&](std::uint64_t stamp) {
    msg::ActuatorCommand c = r.answer_to(stamp);
    c.armed = true;
    for (int i = 0; i < 4; ++i) c.thrust_n[i] = 1.3 * r.vehicle.hover_thrust_n();
    return c;
  };
  for (int k = 0; k < 1500; ++k) {
    r.driver->on_actuator_command(command_for(r.sink.imu_stamps.back()), r.t0);
  }
  ASSERT_FALSE(r.hal->core().ground().on_ground);
  auto t = r.t0;
  for (int k = 0; k < 4; ++k) {
    const std::uint64_t missed = r.sink.imu_stamps.back();
    t += 250ms;
    r.driver->on_tick(t);
    ASSERT_NE(r.sink.imu_stamps.back(), missed) << "a missed step still steps";
    EXPECT_EQ(r.driver->on_actuator_command(command_for(missed), t),
              ActuatorCommandGate::Verdict::kAccepted);
  }
  EXPECT_FALSE(r.hal->fallback_engaged());
  t += 250ms;
  r.driver->on_tick(t);
  EXPECT_TRUE(r.hal->fallback_engaged()) << "five misses in a row, late answers between them";
  EXPECT_EQ(r.hal->status().missed_steps, 5u);
}

TEST(SimDriver, ALockstepTimeoutIsAMissedStepThatStillSteps) {
  Rig r(true);
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0);
  r.driver->on_tick(r.t0 + 250ms);
  EXPECT_EQ(r.driver->steps(), 2u);
  EXPECT_EQ(r.hal->status().missed_steps, 1u);
  EXPECT_TRUE(r.driver->awaiting());
}

// The pipeline reads its hops best effort: a step whose sample was lost on the way is said
// again, its imu only, until answered, and is then no missed step.
TEST(SimDriver, AnUnansweredStepIsSaidAgainUntilItIsAnswered) {
  Rig r(true);
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0);
  const std::uint64_t awaited = r.sink.imu_stamps.back();
  const int publishes = r.sink.publishes;
  r.driver->on_tick(r.t0 + 9ms);
  EXPECT_EQ(r.driver->step_repeats(), 0u);
  r.driver->on_tick(r.t0 + 10ms);
  r.driver->on_tick(r.t0 + 15ms);
  r.driver->on_tick(r.t0 + 20ms);
  EXPECT_EQ(r.driver->step_repeats(), 2u);
  ASSERT_EQ(r.sink.repeated_imu_stamps.size(), 2u);
  EXPECT_EQ(r.sink.repeated_imu_stamps[0], awaited);
  EXPECT_EQ(r.sink.repeated_imu_stamps[1], awaited);
  EXPECT_EQ(r.sink.publishes, publishes);  // truth and clock are not said again
  EXPECT_EQ(r.driver->steps(), 1u);

  r.driver->on_actuator_command(r.answer_to(awaited), r.t0 + 21ms);
  EXPECT_EQ(r.driver->steps(), 2u);
  // The next step has its own 10 ms; a late copy of the old answer moves nothing.
  r.driver->on_actuator_command(r.answer_to(awaited), r.t0 + 22ms);
  r.driver->on_tick(r.t0 + 30ms);
  EXPECT_EQ(r.driver->step_repeats(), 2u);
  EXPECT_EQ(r.driver->steps(), 2u);
  r.driver->on_tick(r.t0 + 31ms);
  EXPECT_EQ(r.driver->step_repeats(), 3u);
  EXPECT_EQ(r.sink.repeated_imu_stamps.back(), r.sink.imu_stamps.back());
  EXPECT_EQ(r.hal->status().missed_steps, 0u);
  EXPECT_EQ(r.driver->repeats(), 0u);
}

TEST(SimDriver, StepsWithoutAnImuSampleDoNotWait) {
  Rig r(true, 250.0);  // an imu every fourth physics step
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0);
  EXPECT_EQ(r.driver->steps(), 4u);
  EXPECT_EQ(r.sink.imu_stamps.size(), 2u);
  EXPECT_EQ(r.sink.publishes, 5);  // every step publishes truth and clock
}

TEST(SimDriver, RealTimeFollowsTheWallClockAndCapsTheCatchUp) {
  Rig r(false);
  r.driver->on_tick(r.t0 + 10ms);
  EXPECT_EQ(r.driver->steps(), 10u);
  r.driver->on_tick(r.t0 + 10ms);
  EXPECT_EQ(r.driver->steps(), 10u);
  r.driver->on_tick(r.t0 + 1000ms);  // a stall: 990 steps due, 50 taken
  EXPECT_EQ(r.driver->steps(), 60u);
  EXPECT_GT(r.driver->overruns(), 900u);
  r.driver->on_tick(r.t0 + 1005ms);
  EXPECT_EQ(r.driver->steps(), 65u);
}

// Armed on the ground in real time, the HAL disarms when the pipeline goes quiet for 50 ms.
// Here the HAL's own thread stalls for 45 ms first and the pipeline then takes 8 ms to
// answer the samples the HAL catches up on: the stall is the HAL's, not the pipeline's.
struct ArmedRig : Rig {
  explicit ArmedRig(std::chrono::nanoseconds stall_excused_from)
      : Rig(false, 1000.0, 200ms, stall_excused_from) {
    // The pipeline answers the first step, or the arm is refused.
    driver->on_actuator_command(answer_to(sink.imu_stamps.back()), t0);
    msg::Command arm;
    arm.kind = msg::CMD_ARM;
    std::string reason;
    EXPECT_EQ(hal->on_command(arm, reason), msg::ACK_ACCEPTED) << reason;
  }
  void tick(int ms) { driver->on_tick(t0 + std::chrono::milliseconds(ms)); }
  void answer_newest(int ms) {
    driver->on_actuator_command(answer_to(sink.imu_stamps.back()),
                                t0 + std::chrono::milliseconds(ms));
  }
  // Every tick answered on time, from `from` to `to` ms.
  void fly(int from, int to) {
    for (int ms = from; ms <= to; ++ms) {
      tick(ms);
      answer_newest(ms);
    }
  }
  void stall_then_answer_late() {
    fly(1, 20);
    tick(65);  // 45 ms late: 45 steps at once, none of them answerable before now
    for (int ms = 66; ms <= 72; ++ms) tick(ms);
    answer_newest(73);
  }
};

TEST(SimDriver, AStallOfTheHalItselfIsNotHeldAgainstThePipeline) {
  ArmedRig r(20ms);
  r.stall_then_answer_late();
  EXPECT_TRUE(r.hal->armed()) << r.hal->last_event();
  r.fly(73, 200);
  EXPECT_TRUE(r.hal->armed()) << r.hal->last_event();

  // The excuse does not outlive the stall: silence from here disarms at the limit.
  const std::uint64_t last_answered = r.sink.imu_stamps.back();
  int ms = 201;
  for (; ms < 400 && r.hal->armed(); ++ms) r.tick(ms);
  ASSERT_FALSE(r.hal->armed());
  EXPECT_NE(r.hal->last_event().find("stopped while on the ground"), std::string::npos)
      << r.hal->last_event();
  const double quiet_ms = static_cast<double>(r.hal->now_ns() - last_answered) * 1e-6;
  EXPECT_GT(quiet_ms, 50.0);
  EXPECT_LE(quiet_ms, 53.0);
}

TEST(SimDriver, TheExcuseIsTheStallAndNoMore) {
  // 44 of the 45 steps caught up are the stall; the tick's own step is not. With nobody
  // answering after it, the limit runs out 44 ms later than it would have.
  ArmedRig r(20ms);
  r.fly(1, 20);
  r.tick(65);
  for (int ms = 66; ms <= 115; ++ms) r.tick(ms);
  EXPECT_TRUE(r.hal->armed()) << "sim time 114 ms: 50 ms since the answer to 20, less 44";
  r.tick(116);
  EXPECT_FALSE(r.hal->armed());
}

TEST(SimDriver, AHalStarvedAgainAndAgainIsExcusedOneLimitInAll) {
  // A dead pipeline and a HAL run only every 25 ms: each tick would excuse 24 ms, and the
  // silence would grow by 1 ms a tick. Capped at one limit, it disarms within two.
  ArmedRig r(20ms);
  r.fly(1, 20);
  for (int ms = 45; ms <= 120; ms += 25) r.tick(ms);
  EXPECT_TRUE(r.hal->armed());
  EXPECT_EQ(r.driver->stalls(), 4u);
  r.tick(145);
  EXPECT_FALSE(r.hal->armed()) << "100 ms after the last answer, 50 of them excused";
}

TEST(SimDriver, WithoutTheExcuseTheSameStallWouldHaveDisarmed) {
  // The control case: the same run, judging the stall against the pipeline.
  ArmedRig r(std::chrono::hours(1));
  r.stall_then_answer_late();
  EXPECT_FALSE(r.hal->armed());
}

TEST(SimDriver, TimerJitterStaysOnThePipelinesAccount) {
  // Ticks 2 ms apart (each a step late) are not a stall: a dead pipeline still disarms the
  // HAL 50 ms after its last answer, not later.
  ArmedRig r(20ms);
  r.fly(1, 20);
  const std::uint64_t last_answered = r.sink.imu_stamps.back();
  int ms = 22;
  for (; ms < 200 && r.hal->armed(); ms += 2) r.tick(ms);
  ASSERT_FALSE(r.hal->armed());
  const double quiet_ms = static_cast<double>(r.hal->now_ns() - last_answered) * 1e-6;
  EXPECT_LE(quiet_ms, 53.0);
}

TEST(SimDriver, ARunUntilLimitPausesLockstepWithoutMissingSteps) {
  Rig r(true);
  std::string reason;
  ASSERT_EQ(r.driver->run_until(0.005, r.t0, reason), msg::ACK_ACCEPTED) << reason;
  for (int k = 0; k < 10; ++k) {
    r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0);
  }
  EXPECT_EQ(r.driver->steps(), 5u);
  EXPECT_TRUE(r.driver->paused());
  EXPECT_FALSE(r.driver->awaiting());
  r.driver->on_tick(r.t0 + 5s);  // a long pause is not a missed step
  EXPECT_EQ(r.driver->steps(), 5u);
  EXPECT_EQ(r.hal->status().missed_steps, 0u);

  ASSERT_EQ(r.driver->run_until(0.007, r.t0 + 5s, reason), msg::ACK_ACCEPTED);
  EXPECT_FALSE(r.driver->paused());
  EXPECT_TRUE(r.driver->awaiting());  // step 5's imu was already answered; step 6 is out
  EXPECT_EQ(r.driver->steps(), 6u);
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0 + 5s);
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0 + 5s);
  EXPECT_EQ(r.driver->steps(), 7u);
  EXPECT_TRUE(r.driver->paused());

  ASSERT_EQ(r.driver->run_until(-1.0, r.t0 + 5s, reason), msg::ACK_ACCEPTED);
  r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0 + 5s);
  EXPECT_EQ(r.driver->steps(), 9u);
}

TEST(SimDriver, RunUntilIsRefusedInRealTimeAndForNonsense) {
  Rig rt(false);
  std::string reason;
  EXPECT_EQ(rt.driver->run_until(1.0, rt.t0, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("lockstep"), std::string::npos);
  EXPECT_EQ(rt.driver->bad_requests(), 0u) << "refused for the HAL's mode, not for what it asked";
  Rig ls(true);
  EXPECT_EQ(ls.driver->run_until(std::nan(""), ls.t0, reason), msg::ACK_REJECTED);
  EXPECT_EQ(ls.driver->run_until(1e9, ls.t0, reason), msg::ACK_REJECTED);
  EXPECT_FALSE(ls.driver->paused());
  EXPECT_EQ(ls.driver->bad_requests(), 2u) << "bad inputs, for the service to count";
}

TEST(SimDriver, ARunUntilStampIsTheStepOfThatStampAndOneBeforeTheStartIsABadRequest) {
  Rig r(true);
  std::string reason;
  const double epoch = static_cast<double>(r.hal->epoch_ns());
  ASSERT_EQ(r.driver->run_until_stamp(epoch + 3e6, r.t0, reason), msg::ACK_ACCEPTED) << reason;
  for (int k = 0; k < 10; ++k) {
    r.driver->on_actuator_command(r.answer_to(r.sink.imu_stamps.back()), r.t0);
  }
  EXPECT_EQ(r.driver->steps(), 3u);
  EXPECT_TRUE(r.driver->paused());
  EXPECT_EQ(r.driver->run_until_stamp(epoch - 1e6, r.t0, reason), msg::ACK_REJECTED);
  EXPECT_NE(reason.find("before the simulation's start"), std::string::npos) << reason;
  EXPECT_EQ(r.driver->run_until_stamp(std::nan(""), r.t0, reason), msg::ACK_REJECTED);
  EXPECT_EQ(r.driver->bad_requests(), 2u);
  EXPECT_TRUE(r.driver->paused()) << "a refused limit leaves the one in force";
  ASSERT_EQ(r.driver->run_until_stamp(-1.0, r.t0, reason), msg::ACK_ACCEPTED);
  EXPECT_FALSE(r.driver->paused());
}

}  // namespace
}  // namespace omni::hal_sim
