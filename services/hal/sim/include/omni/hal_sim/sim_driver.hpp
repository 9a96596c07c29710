#ifndef OMNI_HAL_SIM_SIM_DRIVER_HPP
#define OMNI_HAL_SIM_SIM_DRIVER_HPP

#include <chrono>
#include <cstdint>
#include <string>

#include "omni/hal_sim/sim_hal.hpp"
#include "omni/hal_sim/step_pairing.hpp"

namespace omni::hal_sim {

// When SimHal steps (DESIGN.md §5):
//   lockstep  - a step's sensors go out, then the HAL waits for the actuator_command whose
//               origin_ns is that step's imu stamp and integrates as soon as it comes. A
//               command that does not come within step_timeout is a missed step: the last
//               command is held and the step is taken. Steps without an imu sample (imu slower
//               than the physics) do not wait. Until the first answer ever comes, a timeout
//               re-sends the first step instead (the graph is still discovering itself), so a
//               seeded run starts the same however long discovery takes. While the fallback lander
//               flies, nobody is answering, so it steps on the wall clock instead.
//               A run-until limit (lockstep only) pauses it at a given sim time: a scripted
//               flight sends its commands while nothing moves, so they take effect at the same
//               step in every run with the same seed, however loaded the machine is.
//   real time - steps follow the wall clock; each tick takes the steps that are due, at most
//               max_catch_up_steps, and counts the rest as overruns (sim time then lags).
//               A tick late by stall_excused_from or more means the HAL's own thread stood
//               still: the steps it catches up on are excused from the command watchdog, which
//               would otherwise land a vehicle whose pipeline had been sent nothing to answer.
// Everything runs on the caller's thread: the service calls it from its executor's callbacks,
// tests call it directly. Publishing goes through the Sink.
class SimDriver {
 public:
  using WallClock = std::chrono::steady_clock;

  struct Sink {
    virtual ~Sink() = default;
    virtual void publish(const SimHal::Outputs& outputs) = 0;
    // The step's pipeline inputs again (its poses and imu), unchanged: see step_repeat.
    virtual void repeat(const SimHal::Outputs& outputs) = 0;
  };

  struct Options {
    bool lockstep = false;
    std::chrono::nanoseconds step_timeout = std::chrono::milliseconds(200);
    // Until the first answer, the first step is said again this often (at most step_timeout):
    // a graph still discovering itself loses what was said before it matched, and each repeat
    // is answered as a repeat, so saying it often costs nothing but shortens the start.
    std::chrono::nanoseconds first_step_repeat = std::chrono::milliseconds(250);
    // After the first answer, an unanswered step is said again this often until step_timeout.
    // The pipeline reads its hops best effort (bus::qos::kLockstepChain), so a sample lost on
    // loopback is repaired here, not by DDS; every stage answers a repeat with its first answer.
    std::chrono::nanoseconds step_repeat = std::chrono::milliseconds(10);
    std::uint32_t max_catch_up_steps = 50;
    // Shorter lateness stays on the pipeline's account, so jitter cannot stretch the
    // watchdog's limit; below it, the pipeline still has 30 of its 50 ms to answer what the
    // HAL catches up on. A trip after a dead pipeline comes later by the stalls excused, at
    // most one limit in all (CommandWatchdog::excuse).
    std::chrono::nanoseconds stall_excused_from = std::chrono::milliseconds(20);
  };

  SimDriver(SimHal& hal, Sink& sink, const Options& options);

  // Publishes the sensors of time 0.
  void start(WallClock::time_point now);
  // Offers the command to the HAL; in lockstep, an answer to the awaited step takes it.
  ActuatorCommandGate::Verdict on_actuator_command(const msg::ActuatorCommand& cmd,
                                                   WallClock::time_point now);
  // Call often (every millisecond or so): paces real time, notices lockstep timeouts.
  void on_tick(WallClock::time_point now);

  // Lockstep: integrate no further than sim time `t_s` (the step nearest it); a negative
  // time lifts the limit. Resumes at once when the new limit is ahead. Returns a
  // CommandAck result, with the reason in `reason`.
  std::uint8_t run_until(double t_s, WallClock::time_point now, std::string& reason);
  // The same limit named by the step's stamp (CMD_SIM_RUN_UNTIL's param 0, ns; negative lifts
  // it): a scripted flight reads stamps from our own messages, so it need not know the epoch.
  std::uint8_t run_until_stamp(double stamp_ns, WallClock::time_point now, std::string& reason);
  bool paused() const { return paused_; }
  // Run-until times refused for what they asked (not finite, too far, before the start), not for
  // the HAL's mode.
  std::uint64_t bad_requests() const { return bad_requests_; }

  bool awaiting() const { return pairing_.state() == StepPairing::State::kWaiting; }
  std::uint64_t overruns() const { return overruns_; }
  // Real time: ticks late by stall_excused_from or more, and the time they caught up on.
  std::uint64_t stalls() const { return stalls_; }
  std::uint64_t stalled_ns() const { return stalled_ns_; }
  std::uint64_t steps() const { return steps_; }
  // Lockstep: times the first step was re-sent while waiting for the graph.
  std::uint64_t repeats() const { return repeats_; }
  // Lockstep: times a later step was said again (step_repeat).
  std::uint64_t step_repeats() const { return step_repeats_; }

 private:
  // One physics step, then the next step's sensors out.
  void step_once();
  // Lockstep: steps on until a step's imu has to be answered.
  void run_until_awaiting(WallClock::time_point now);
  void pace(WallClock::time_point now);
  void await_first_answer(std::uint64_t imu_stamp_ns, WallClock::time_point now);
  bool at_limit() const;

  SimHal& hal_;
  Sink& sink_;
  Options options_;
  StepPairing pairing_;
  WallClock::time_point wall_zero_{};
  double wall_zero_sim_s_ = 0.0;
  bool free_running_ = false;
  bool answered_once_ = false;
  bool limited_ = false;
  bool paused_ = false;
  std::uint64_t bad_requests_ = 0;
  std::uint64_t limit_step_ = 0;
  std::uint64_t repeats_ = 0;
  std::uint64_t step_repeats_ = 0;
  WallClock::time_point next_repeat_{};
  std::uint64_t overruns_ = 0;
  std::uint64_t stalls_ = 0;
  std::uint64_t stalled_ns_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace omni::hal_sim

#endif
