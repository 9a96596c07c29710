#ifndef OMNI_HAL_SIM_SIM_HAL_HPP
#define OMNI_HAL_SIM_SIM_HAL_HPP

#include <array>
#include <cstdint>
#include <string>

#include "omni/hal_sim/actuator_command_gate.hpp"
#include "omni/hal_sim/actuator_test.hpp"
#include "omni/hal_sim/disturbance_field.hpp"
#include "omni/hal_sim/fallback_lander.hpp"
#include "omni/hal_sim/scenario.hpp"
#include "omni/hal_sim/sensors/imu_model.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"
#include "omni/hal_sim/step_pairing.hpp"
#include "omni/model/simulator_core.hpp"
#include "omni/msg/actuator_command.hpp"
#include "omni/msg/clock.hpp"
#include "omni/msg/command.hpp"
#include "omni/msg/health.hpp"
#include "omni/msg/imu.hpp"
#include "omni/msg/mocap_pose.hpp"

namespace omni::hal_sim {

struct SimHalOptions {
  Scenario scenario;
  std::uint64_t seed = 1;
  std::uint32_t clock_id = 1;
  bool lockstep = false;
  // Stamp of sim time 0: 1 s in lockstep (so no message is ever stamped 0, which the imu's
  // mocap_seq and several consumers reserve), CLOCK_MONOTONIC at start in real time.
  std::uint64_t epoch_ns = 1'000'000'000;
  // Real time: armed and no fresh actuator_command for this long (data time) -> the fallback.
  double command_timeout_s = 0.05;
  // Lockstep: this many missed steps in a row (each a wall-clock timeout) -> the fallback.
  std::uint32_t fallback_after_missed = 5;
};

// The simulated vehicle without any DDS: physics, actuators, sensors, arming and the PX4-style
// fallback. A main (or a test) drives it one step at a time:
//   sense()   samples the sensors at the current sim time and returns what to publish;
//   advance() integrates one physics step with the command in force.
// Between the two the inputs arrive: on_actuator_command() offers a command to the gate (NaN or
// out-of-range ones are rejected and the last good one stays), on_command() arms and disarms.
//
// What flies, per step: the fallback lander while it is engaged; else, when armed, the gate's
// command in force if it is armed; else motors stopped and tilts neutral. The fallback engages
// when the vehicle is armed and airborne and its commands have gone (real time: older than
// command_timeout_s in data time; lockstep: fallback_after_missed steps in a row missed or
// answered with a rejected command, since a rejected answer moves time on too); on the ground
// the same loss disarms. Once engaged it lands, stops the motors and disarms, and ignores
// actuator commands until then, as PX4 does after an offboard loss. In real time an arm is
// refused until a valid command has come within command_timeout_s: the same watchdog would
// disarm it again at once.
class SimHal {
 public:
  SimHal(const model::VehicleSpec& vehicle, const SimHalOptions& options);

  struct Outputs {
    bool imu_due = false;
    msg::Imu imu;
    std::uint32_t mocap_count = 0;
    std::array<msg::MocapPose, kMocapMaxFramesInFlight> mocap;
    msg::GroundTruth truth;
    msg::SimClock clock;
    msg::ActuatorFeedback feedback;
    // A tenth of a second of sim time begins at this step: hal_status goes out on sim time too,
    // so that a lockstep run many times faster than real time does not look stale to consumers
    // that judge by data time. Any physics step counts, 1 ms or one that does not divide 100 ms.
    bool status_due = false;
  };
  // The sensors at the current time. Mocap frames come first and are numbered 1, 2, ... in
  // publication order; the imu names the last one in mocap_seq.
  const Outputs& sense();
  // What the last sense() produced.
  const Outputs& sense_outputs() const { return out_; }
  void advance();

  ActuatorCommandGate::Verdict on_actuator_command(const msg::ActuatorCommand& cmd);
  // Applies an arm/disarm/kill or a props-off actuator test (refused armed, airborne or during
  // the fallback) and returns the ack result; `reason` says why.
  std::uint8_t on_command(const msg::Command& cmd, std::string& reason);
  // Lockstep: the command for the awaited step did not come.
  void on_missed_step();
  // Lockstep: the command answering the awaited step was refused. It moves time on as an
  // answer does, so without counting it towards the same fallback a pipeline that only answers
  // with garbage would fly the last good command for ever.
  void on_refused_answer();
  // Lockstep: the awaited step was answered with a command the gate took. Only that ends a run
  // of misses: a late answer to a step already missed is accepted (it is newer than the command
  // in force), and if it counted, a pipeline slower than the step timeout would miss every step
  // and never start the fallback.
  void on_answered_step();
  // Real time: the HAL's thread stood still for `ns` and is catching up; the command
  // watchdog does not hold that stretch against the pipeline (CommandWatchdog::excuse).
  void excuse_stall(std::uint64_t ns) { watchdog_.excuse(ns); }

  const msg::HalStatus& status();

  std::uint64_t now_ns() const;
  // Real time: stamps are CLOCK_MONOTONIC, so the epoch is taken when stepping starts, not when
  // the process began building itself; otherwise every stamp trails its publication by the
  // start-up time and the pipeline's measured latency with it. Call before anything is out.
  void rebase_epoch(std::uint64_t wall_ns) {
    options_.epoch_ns = wall_ns - (now_ns() - options_.epoch_ns);
  }
  double time_s() const { return core_.time_s(); }
  // The stamp of sim time 0.
  std::uint64_t epoch_ns() const { return options_.epoch_ns; }
  std::uint32_t clock_id() const { return options_.clock_id; }
  bool armed() const { return armed_; }
  bool fallback_engaged() const { return lander_.engaged(); }
  bool actuator_test_running() const { return actuator_test_.active(); }
  // Commands refused for what they asked, not for the vehicle's state: bad inputs to count.
  std::uint64_t bad_requests() const { return actuator_test_.bad_requests(); }
  std::uint64_t rejected_commands() const { return gate_.rejected(); }
  const ActuatorCommandGate& gate() const { return gate_; }
  const model::SimulatorCore& core() const { return core_; }
  // Human-readable reason of the last change of arming or failsafe, for logs and health.
  const std::string& last_event() const { return last_event_; }

 private:
  std::uint64_t stamp_of(double t_s) const;
  void disarm(const char* why);
  void engage_fallback(const char* why);
  void fill_truth();

  model::VehicleSpec vehicle_;
  SimHalOptions options_;
  model::SimulatorCore core_;
  DisturbanceField disturbance_;
  ImuModel imu_;
  MocapModel mocap_;
  ActuatorCommandGate gate_;
  CommandWatchdog watchdog_;
  FallbackLander lander_;
  ActuatorTest actuator_test_;
  model::ActuatorCommand applied_;
  Outputs out_;
  msg::HalStatus status_{};
  std::uint64_t mocap_published_ = 0;
  std::uint64_t missed_steps_ = 0;
  std::uint32_t consecutive_missed_ = 0;  // steps in a row without an accepted command
  std::uint64_t step_seq_ = 0;
  std::uint64_t status_tenth_ = 0;  // the tenth of a second of sim time the last status was in
  double idle_on_ground_s_ = 0.0;
  bool armed_ = false;
  std::string last_event_;
};

}  // namespace omni::hal_sim

#endif
