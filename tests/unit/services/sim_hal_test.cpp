// The simulated HAL without DDS: arming, the gate, the fallback ladder and repeatability.
#include "omni/hal_sim/sim_hal.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "omni/model/physical_constants.hpp"
#include "omni/model/vehicle.hpp"

namespace omni::hal_sim {
namespace {

model::VehicleSpec x500() {
  return model::load_vehicle_file(std::string(OMNI_SOURCE_DIR) +
                                  "/deploy/vehicles/x500-gimbal.yaml");
}

msg::Command command(std::uint8_t kind, double p0 = 0.0) {
  msg::Command c;
  c.kind = kind;
  c.param[0] = p0;
  return c;
}

// The answer a pipeline gives to the sample just sensed: every rotor at `thrust`, on time.
msg::ActuatorCommand answer(const SimHal& hal, double thrust, bool armed = true) {
  msg::ActuatorCommand c;
  c.hdr = {hal.now_ns(), hal.sense_outputs().imu.hdr.stamp_ns, 1, hal.clock_id()};
  c.rotor_count = 4;
  for (int i = 0; i < 4; ++i) c.thrust_n[static_cast<std::size_t>(i)] = thrust;
  c.armed = armed;
  return c;
}

struct Fixture {
  model::VehicleSpec vehicle = x500();
  SimHalOptions options;
  std::unique_ptr<SimHal> hal;

  explicit Fixture(bool lockstep = false) {
    options.lockstep = lockstep;
    options.clock_id = 77;
    hal = std::make_unique<SimHal>(vehicle, options);
  }
  std::uint8_t send(const msg::Command& c) {
    std::string reason;
    return hal->on_command(c, reason);
  }
  // Arms as a graph does: the pipeline answers the step before (motors safe), then the arm.
  std::uint8_t arm() {
    hal->sense();
    hal->on_actuator_command(answer(*hal, 0.0, false));
    hal->advance();
    return send(command(msg::CMD_ARM));
  }
  // Flies `steps` steps answering each with `thrust` (or not answering when negative).
  void fly(int steps, double thrust) {
    for (int k = 0; k < steps; ++k) {
      hal->sense();
      if (thrust >= 0.0) hal->on_actuator_command(answer(*hal, thrust));
      hal->advance();
    }
  }
  double z() const { return hal->core().state().position_ned_m.z(); }
  double hover() const { return vehicle.hover_thrust_n(); }
};

TEST(SimHal, RestsOnTheGroundDisarmedAndItsImuFeelsGravity) {
  Fixture f;
  f.fly(500, 10.0);  // commands are ignored while disarmed
  EXPECT_TRUE(f.hal->core().ground().on_ground);
  EXPECT_EQ(f.z(), 0.0);
  double mean_az = 0.0;
  for (int k = 0; k < 100; ++k) {
    const msg::Imu& imu = f.hal->sense().imu;
    EXPECT_EQ(imu.hdr.clock_id, 77u);
    mean_az += imu.accel_frd_m_s2[2] / 100;
    f.hal->advance();
  }
  EXPECT_NEAR(mean_az, -model::kStandardGravity_m_s2, 0.05);
  EXPECT_FALSE(f.hal->status().armed);
  EXPECT_TRUE(f.hal->status().ready);
}

TEST(SimHal, ArmedItClimbsOnTheCommandedThrustAndDisarmIsRefusedInTheAir) {
  Fixture f;
  EXPECT_EQ(f.arm(), msg::ACK_ACCEPTED);
  f.fly(1500, 1.3 * f.hover());
  EXPECT_LT(f.z(), -0.3);
  EXPECT_FALSE(f.hal->status().on_ground);
  EXPECT_EQ(f.send(command(msg::CMD_ARM)), msg::ACK_ACCEPTED);  // already armed
  EXPECT_EQ(f.send(command(msg::CMD_DISARM)), msg::ACK_REJECTED);
  EXPECT_TRUE(f.hal->armed());
  EXPECT_EQ(f.send(command(msg::CMD_DISARM, 21196.0)), msg::ACK_ACCEPTED);
  EXPECT_FALSE(f.hal->armed());
}

TEST(SimHal, KillStopsTheMotorsAtOnceEvenInTheAir) {
  Fixture f;
  f.arm();
  f.fly(1000, 1.3 * f.hover());
  const double climbing_vz = f.hal->core().state().velocity_ned_m_s.z();
  EXPECT_EQ(f.send(command(msg::CMD_KILL)), msg::ACK_ACCEPTED);
  f.fly(100, 1.3 * f.hover());
  EXPECT_FALSE(f.hal->armed());
  EXPECT_LT(f.hal->core().actuators().thrust_n.maxCoeff(), 0.5 * f.hover());
  // Towards free fall (g * 0.1 s less the motors spinning down).
  EXPECT_GT(f.hal->core().state().velocity_ned_m_s.z() - climbing_vz, 0.5);
}

TEST(SimHal, ArmingInTheAirIsRefused) {
  Fixture f;
  f.options.scenario.initial.position_ned_m = {0, 0, -2};
  f.hal = std::make_unique<SimHal>(f.vehicle, f.options);
  std::string reason;
  EXPECT_EQ(f.hal->on_command(command(msg::CMD_ARM), reason), msg::ACK_REJECTED);
  EXPECT_EQ(reason, "not on the ground");
}

// In real time an arm waits for the pipeline: the watchdog would take an arm without commands
// back one command timeout later. In lockstep time waits for the pipeline instead.
TEST(SimHal, InRealTimeAnArmIsRefusedUntilThePipelineAnswers) {
  Fixture f;
  std::string reason;
  EXPECT_EQ(f.hal->on_command(command(msg::CMD_ARM), reason), msg::ACK_REJECTED);
  EXPECT_EQ(reason, "no recent actuator_command: the pipeline is not answering");
  f.hal->sense();
  msg::ActuatorCommand nan = answer(*f.hal, 0.0, false);
  nan.tilt_rad[1] = std::nan("");
  f.hal->on_actuator_command(nan);  // refused by the gate: no answer
  f.hal->advance();
  EXPECT_EQ(f.send(command(msg::CMD_ARM)), msg::ACK_REJECTED);
  EXPECT_EQ(f.arm(), msg::ACK_ACCEPTED);
  EXPECT_TRUE(f.hal->armed());
  EXPECT_EQ(f.send(command(msg::CMD_DISARM)), msg::ACK_ACCEPTED);
  // Answers that stopped 60 ms ago are no longer a pipeline answering.
  f.fly(1, 0.0);
  f.fly(60, -1.0);
  EXPECT_EQ(f.send(command(msg::CMD_ARM)), msg::ACK_REJECTED);
  f.fly(1, 0.0);
  EXPECT_EQ(f.send(command(msg::CMD_ARM)), msg::ACK_ACCEPTED);

  Fixture lockstep(true);
  EXPECT_EQ(lockstep.send(command(msg::CMD_ARM)), msg::ACK_ACCEPTED);
}

TEST(SimHal, ANanCommandIsRejectedAndTheLastGoodOneFlies) {
  Fixture f;
  f.arm();
  f.fly(200, 1.3 * f.hover());
  f.hal->sense();
  msg::ActuatorCommand bad = answer(*f.hal, 1.3 * f.hover());
  bad.thrust_n[2] = std::nan("");
  EXPECT_NE(f.hal->on_actuator_command(bad), ActuatorCommandGate::Verdict::kAccepted);
  bad.thrust_n[2] = 1e6;
  EXPECT_NE(f.hal->on_actuator_command(bad), ActuatorCommandGate::Verdict::kAccepted);
  for (int k = 0; k < 20; ++k) f.hal->advance();
  EXPECT_EQ(f.hal->rejected_commands(), 2u);
  EXPECT_TRUE(f.hal->core().actuators().thrust_n.allFinite());
  EXPECT_NEAR(f.hal->core().actuators().thrust_n[2], 1.3 * f.hover(), 0.2);
}

TEST(SimHal, CommandsThatStopInFlightBringThePx4StyleLandingThenDisarm) {
  Fixture f;
  f.arm();
  f.fly(1500, 1.3 * f.hover());
  f.fly(300, f.hover());
  ASSERT_LT(f.z(), -0.5);
  f.fly(150, -1.0);  // silence for 150 ms, beyond the 50 ms limit
  EXPECT_TRUE(f.hal->fallback_engaged());
  EXPECT_EQ(f.hal->status().failsafe, msg::FAILSAFE_FALLBACK_LAND);
  double worst_touchdown = 0.0;
  for (int k = 0; k < 20000 && f.hal->armed(); ++k) {
    f.fly(1, 10.0);  // a late command must not take the vehicle back
    worst_touchdown = std::max(worst_touchdown, f.hal->core().ground().last_touchdown_speed_m_s);
  }
  EXPECT_FALSE(f.hal->armed());
  EXPECT_FALSE(f.hal->fallback_engaged());
  EXPECT_TRUE(f.hal->core().ground().on_ground);
  EXPECT_LT(worst_touchdown, 1.0);
  EXPECT_NE(f.hal->last_event().find("fallback landing complete"), std::string::npos);
}

TEST(SimHal, CommandsThatStopOnTheGroundDisarm) {
  Fixture f;
  f.arm();
  f.fly(200, -1.0);
  EXPECT_FALSE(f.hal->armed());
  EXPECT_FALSE(f.hal->fallback_engaged());
}

TEST(SimHal, ArmedOnTheGroundWithMotorsOffItDisarmsAfterTwoSeconds) {
  Fixture f;
  f.arm();
  for (int k = 0; k < 1900; ++k) {
    f.hal->sense();
    f.hal->on_actuator_command(answer(*f.hal, 0.0, false));
    f.hal->advance();
  }
  EXPECT_TRUE(f.hal->armed());
  for (int k = 0; k < 200; ++k) {
    f.hal->sense();
    f.hal->on_actuator_command(answer(*f.hal, 0.0, false));
    f.hal->advance();
  }
  EXPECT_FALSE(f.hal->armed());
}

TEST(SimHal, InLockstepOnlyMissedStepsInARowStartTheFallback) {
  Fixture f(true);
  f.send(command(msg::CMD_ARM));
  f.fly(1500, 1.3 * f.hover());
  f.fly(200, -1.0);  // silence alone is not a failure in lockstep: time waits
  EXPECT_FALSE(f.hal->fallback_engaged());
  for (int i = 0; i < 4; ++i) f.hal->on_missed_step();
  EXPECT_FALSE(f.hal->fallback_engaged());
  f.hal->on_missed_step();
  EXPECT_TRUE(f.hal->fallback_engaged());
  EXPECT_EQ(f.hal->status().missed_steps, 5u);
}

TEST(SimHal, MocapPosesAreNumberedInOrderAndTheImuNamesTheLast) {
  Fixture f;
  std::uint64_t last_seq = 0;
  std::uint64_t last_imu_seq = 0;
  int poses = 0;
  for (int k = 0; k < 1000; ++k) {
    const SimHal::Outputs& out = f.hal->sense();
    for (std::uint32_t i = 0; i < out.mocap_count; ++i) {
      EXPECT_EQ(out.mocap[i].hdr.seq, last_seq + 1);
      last_seq = out.mocap[i].hdr.seq;
      // Stamped at exposure, older than the imu it travels with by the latency.
      EXPECT_LT(out.mocap[i].hdr.stamp_ns, out.imu.hdr.stamp_ns);
      ++poses;
    }
    ASSERT_TRUE(out.imu_due);
    EXPECT_EQ(out.imu.mocap_seq, last_seq);
    EXPECT_EQ(out.imu.hdr.seq, last_imu_seq + 1);
    last_imu_seq = out.imu.hdr.seq;
    EXPECT_GE(out.imu.hdr.stamp_ns, 1'000'000'000u);
    f.hal->advance();
  }
  EXPECT_NEAR(poses, 120, 1);
}

// hal_status goes out every 100 ms of sim time, on the step that begins each tenth of a second:
// on the multiples themselves at 1 ms, and as often with a step that does not divide 100 ms.
TEST(SimHal, AStatusIsDueEveryTenthOfASecondOfSimTimeWhateverTheStep) {
  for (const double dt : {1e-3, 1.0 / 600.0, 0.0033}) {
    SCOPED_TRACE(dt);
    SimHalOptions options;
    options.lockstep = true;
    options.scenario.physics.dt_s = dt;
    SimHal hal(x500(), options);
    std::vector<std::uint64_t> due_at;
    while (hal.sense().clock.sim_time_ns < 2'000'000'000) {
      if (hal.sense_outputs().status_due) due_at.push_back(hal.sense_outputs().clock.sim_time_ns);
      hal.advance();
    }
    ASSERT_EQ(due_at.size(), 20u);
    for (std::size_t i = 0; i < due_at.size(); ++i) {
      const std::uint64_t tenth = i * 100'000'000;
      EXPECT_GE(due_at[i], tenth);
      EXPECT_LT(due_at[i], tenth + static_cast<std::uint64_t>(dt * 1e9) + 1);
    }
    if (dt == 1e-3) {
      EXPECT_EQ(due_at[3], 300'000'000u);
    }
  }
}

// Same seed, same commands: the same flight to the last bit; another seed, other sensors.
TEST(SimHal, TheSameSeedRepeatsBitForBit) {
  const auto flight = [](std::uint64_t seed) {
    Fixture f;
    f.options.seed = seed;
    f.options.scenario.gusts = {0.5, 1.0};
    f.hal = std::make_unique<SimHal>(f.vehicle, f.options);
    f.arm();
    std::vector<double> trace;
    for (int k = 0; k < 2000; ++k) {
      const SimHal::Outputs& out = f.hal->sense();
      trace.push_back(out.imu.gyro_frd_rad_s[0]);
      // A command that depends on the noisy imu, as a real pipeline's does.
      f.hal->on_actuator_command(answer(*f.hal, 1.2 * f.hover() + 0.1 * out.imu.accel_frd_m_s2[0]));
      f.hal->advance();
    }
    trace.push_back(f.hal->core().state().position_ned_m.x());
    trace.push_back(f.hal->core().state().position_ned_m.z());
    return trace;
  };
  EXPECT_EQ(flight(5), flight(5));
  EXPECT_NE(flight(5), flight(6));
}

}  // namespace
}  // namespace omni::hal_sim
