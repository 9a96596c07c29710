#include "omni/hal_sim/sim_driver.hpp"

#include <algorithm>
#include <cmath>

namespace omni::hal_sim {

SimDriver::SimDriver(SimHal& hal, Sink& sink, const Options& options)
    : hal_(hal), sink_(sink), options_(options), pairing_(options.step_timeout, 1) {}

void SimDriver::start(WallClock::time_point now) {
  wall_zero_ = now;
  wall_zero_sim_s_ = hal_.time_s();
  const SimHal::Outputs& out = hal_.sense();
  sink_.publish(out);
  if (!options_.lockstep) return;
  if (out.imu_due) {
    await_first_answer(out.imu.hdr.stamp_ns, now);
  } else {
    run_until_awaiting(now);
  }
}

void SimDriver::await_first_answer(std::uint64_t imu_stamp_ns, WallClock::time_point now) {
  pairing_.await(imu_stamp_ns, now, std::min(options_.first_step_repeat, options_.step_timeout));
}

void SimDriver::step_once() {
  hal_.advance();
  ++steps_;
  sink_.publish(hal_.sense());
}

bool SimDriver::at_limit() const {
  return limited_ && static_cast<std::uint64_t>(hal_.core().step_count()) >= limit_step_;
}

std::uint8_t SimDriver::run_until(double t_s, WallClock::time_point now, std::string& reason) {
  if (!options_.lockstep) {
    reason = "only a lockstep HAL can pause; this one follows the wall clock";
    return msg::ACK_REJECTED;
  }
  if (!std::isfinite(t_s) || t_s > 1e6) {
    ++bad_requests_;
    reason = "run-until time must be finite and at most 1e6 s";
    return msg::ACK_REJECTED;
  }
  if (t_s < 0.0) {
    limited_ = false;
    reason = "running without a limit";
  } else {
    limited_ = true;
    limit_step_ = static_cast<std::uint64_t>(std::llround(t_s / hal_.core().dt_s()));
    reason = "pausing at step " + std::to_string(limit_step_);
  }
  if (paused_ && !at_limit()) {
    paused_ = false;
    run_until_awaiting(now);
  }
  return msg::ACK_ACCEPTED;
}

std::uint8_t SimDriver::run_until_stamp(double stamp_ns, WallClock::time_point now,
                                        std::string& reason) {
  const double epoch_ns = static_cast<double>(hal_.epoch_ns());
  if (stamp_ns >= 0.0 && stamp_ns < epoch_ns) {
    ++bad_requests_;
    reason = "run-until stamp is before the simulation's start";
    return msg::ACK_REJECTED;
  }
  // A NaN stamp passes both comparisons and is refused by run_until as not finite.
  return run_until(stamp_ns < 0.0 ? -1.0 : (stamp_ns - epoch_ns) * 1e-9, now, reason);
}

void SimDriver::run_until_awaiting(WallClock::time_point now) {
  // Bounded, so a physics rate far above the imu rate cannot hold the thread forever.
  for (int i = 0; i < 100000; ++i) {
    if (at_limit()) {
      paused_ = true;
      return;
    }
    if (hal_.fallback_engaged()) {
      // Nobody answers a fallback landing: fly it on the wall clock from here.
      free_running_ = true;
      wall_zero_ = now;
      wall_zero_sim_s_ = hal_.time_s();
      return;
    }
    step_once();
    const SimHal::Outputs& out = hal_.sense_outputs();
    if (out.imu_due && !hal_.fallback_engaged()) {
      if (answered_once_) {
        pairing_.await(out.imu.hdr.stamp_ns, now);
        next_repeat_ = now + options_.step_repeat;
      } else {
        await_first_answer(out.imu.hdr.stamp_ns, now);
      }
      return;
    }
  }
}

ActuatorCommandGate::Verdict SimDriver::on_actuator_command(const msg::ActuatorCommand& cmd,
                                                            WallClock::time_point now) {
  const auto verdict = hal_.on_actuator_command(cmd);
  // A rejected command still answers its step: the stage spoke, with something unusable, and
  // the last good command is held. Waiting on would only stall the loop into a timeout.
  if (options_.lockstep && !free_running_ && pairing_.answer(cmd.hdr.origin_ns)) {
    if (verdict == ActuatorCommandGate::Verdict::kAccepted) {
      hal_.on_answered_step();
    } else {
      hal_.on_refused_answer();
    }
    answered_once_ = true;
    run_until_awaiting(now);
  }
  return verdict;
}

void SimDriver::pace(WallClock::time_point now) {
  const double wall_s = std::chrono::duration<double>(now - wall_zero_).count();
  const double due_s = wall_zero_sim_s_ + wall_s;
  const double dt = hal_.core().dt_s();
  // The first due step is the one this tick is for; the rest is how long the HAL stood still.
  const double late_steps = std::floor((due_s - hal_.time_s()) / dt + 1e-9) - 1.0;
  if (late_steps >= 1.0 &&
      late_steps * dt >= std::chrono::duration<double>(options_.stall_excused_from).count()) {
    const double caught_up =
        std::max(0.0, std::min(late_steps, double(options_.max_catch_up_steps) - 1.0));
    const auto ns = static_cast<std::uint64_t>(std::llround(caught_up * dt * 1e9));
    hal_.excuse_stall(ns);
    ++stalls_;
    stalled_ns_ += ns;
  }
  std::uint32_t taken = 0;
  while (hal_.time_s() + dt <= due_s + 1e-12) {
    if (taken == options_.max_catch_up_steps) {
      // Behind the wall clock: give up the backlog rather than spiral.
      const double behind = std::floor((due_s - hal_.time_s()) / dt);
      overruns_ += static_cast<std::uint64_t>(behind);
      wall_zero_ = now;
      wall_zero_sim_s_ = hal_.time_s();
      return;
    }
    step_once();
    ++taken;
  }
}

void SimDriver::on_tick(WallClock::time_point now) {
  if (!options_.lockstep) {
    pace(now);
    return;
  }
  if (paused_) return;
  if (free_running_) {
    pace(now);
    if (!hal_.fallback_engaged()) {
      // Landed and disarmed: back to waiting for the graph at the next imu.
      free_running_ = false;
      run_until_awaiting(now);
    }
    return;
  }
  if (pairing_.poll(now) == StepPairing::State::kMissed) {
    if (!answered_once_) {
      // Nobody has answered yet: the graph is still coming up and may simply have missed the
      // first sample. Say it again rather than let time run, so a run's first step does not
      // depend on how long discovery took.
      const SimHal::Outputs& out = hal_.sense_outputs();
      sink_.publish(out);
      await_first_answer(out.imu.hdr.stamp_ns, now);
      ++repeats_;
      return;
    }
    hal_.on_missed_step();
    run_until_awaiting(now);
    return;
  }
  if (answered_once_ && pairing_.state() == StepPairing::State::kWaiting && now >= next_repeat_) {
    sink_.repeat(hal_.sense_outputs());
    ++step_repeats_;
    next_repeat_ = now + options_.step_repeat;
  }
}

}  // namespace omni::hal_sim
