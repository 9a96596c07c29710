#include "omni/hal_px4/offboard_link.hpp"

#include <fmt/format.h>

#include "omni/hal_px4/px4_clock.hpp"
#include "omni/msg/health.hpp"
#include "omni/runtime/command_ack.hpp"

namespace omni::hal_px4 {

namespace {
namespace Cmd = px4_msgs::msg::VehicleCommand_Constants;
namespace Ack = px4_msgs::msg::VehicleCommandAck_Constants;
namespace Status = px4_msgs::msg::VehicleStatus_Constants;

// MAVLink MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, and PX4's custom main modes
// (px4_custom_mode.h): 6 = OFFBOARD, 4 = AUTO with sub mode 3 = LOITER.
constexpr float kCustomModeEnabled = 1.f;
constexpr float kMainModeOffboard = 6.f;
constexpr float kMainModeAuto = 4.f;
constexpr float kAutoLoiter = 3.f;
// MAV_CMD_COMPONENT_ARM_DISARM param2 that forces a disarm in the air.
constexpr float kForceDisarm = 21196.f;
}  // namespace

const char* to_string(OffboardLink::Phase phase) {
  switch (phase) {
    case OffboardLink::Phase::kConnecting:
      return "connecting";
    case OffboardLink::Phase::kRefused:
      return "refused";
    case OffboardLink::Phase::kReady:
      return "ready";
    case OffboardLink::Phase::kStarting:
      return "starting";
    case OffboardLink::Phase::kActive:
      return "active";
    case OffboardLink::Phase::kTakenOver:
      return "taken over";
    case OffboardLink::Phase::kFallback:
      return "fallback";
  }
  return "?";
}

const char* px4_result_name(std::uint8_t result) {
  switch (result) {
    case Ack::VEHICLE_CMD_RESULT_ACCEPTED:
      return "ACCEPTED";
    case Ack::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED:
      return "TEMPORARILY_REJECTED";
    case Ack::VEHICLE_CMD_RESULT_DENIED:
      return "DENIED";
    case Ack::VEHICLE_CMD_RESULT_UNSUPPORTED:
      return "UNSUPPORTED";
    case Ack::VEHICLE_CMD_RESULT_FAILED:
      return "FAILED";
    case Ack::VEHICLE_CMD_RESULT_IN_PROGRESS:
      return "IN_PROGRESS";
    case Ack::VEHICLE_CMD_RESULT_CANCELLED:
      return "CANCELLED";
  }
  return "unknown result";
}

OffboardLink::OffboardLink(LinkConfig c, std::string responder)
    : config(c),
      responder_(std::move(responder)),
      watchdog_(std::chrono::nanoseconds(config.command_deadline_ns)) {}

bool OffboardLink::heartbeat_due(std::uint64_t now_ns) const {
  if (!offers_offboard()) return false;
  return !heartbeat_since_ns_ || now_ns >= last_heartbeat_ns_ + config.heartbeat_period_ns;
}

bool OffboardLink::offers_offboard() const {
  // Not before PX4's state is known: a HAL restarted in flight would otherwise feed the heartbeat
  // of a flight it does not fly, and PX4's own offboard-loss failsafe (COM_OF_LOSS_T) never come.
  return phase_ != Phase::kConnecting && setpoints_allowed() && !held_off();
}

bool OffboardLink::needs_reentry() const {
  return phase_ == Phase::kTakenOver || phase_ == Phase::kFallback || held_off();
}

void OffboardLink::stop_offering(Phase phase) {
  phase_ = phase;
  heartbeat_since_ns_.reset();
}

bool OffboardLink::held_off() const {
  return phase_ == Phase::kReady && armed_ && nav_state_ != Status::NAVIGATION_STATE_OFFBOARD;
}

void OffboardLink::abandon_start(std::uint64_t now_ns, Outbox& out, bool offboard_accepted) {
  // PX4 armed and switched to offboard by this start (it accepted DO_SET_MODE, or says so), with
  // no setpoints to come: it is given a mode of its own, the fallback's. Not on a guess: a
  // DO_SET_MODE whose answer was lost may have left the pilot flying.
  if (armed_ && (offboard_accepted || nav_state_ == Status::NAVIGATION_STATE_OFFBOARD)) {
    enter_fallback(now_ns, out, "the arm did not complete after PX4 may have entered offboard");
    return;
  }
  // A re-entry that does not happen leaves PX4 where it was, flown by the pilot or landing: the
  // phase it came from, heartbeat stopped, not one that offers offboard with no setpoints.
  if (start_from_ == Phase::kTakenOver || start_from_ == Phase::kFallback) {
    stop_offering(start_from_);
  } else {
    phase_ = Phase::kReady;
  }
}

void OffboardLink::heartbeat_sent(std::uint64_t now_ns) {
  // After a gap PX4 may have stopped offering offboard; its warm-up is counted again.
  if (!heartbeat_since_ns_ || now_ns > last_heartbeat_ns_ + 2 * config.heartbeat_period_ns) {
    heartbeat_since_ns_ = now_ns;
  }
  last_heartbeat_ns_ = now_ns;
}

void OffboardLink::on_px4_restart(std::uint64_t now_ns) {
  if (heartbeat_since_ns_) heartbeat_since_ns_ = now_ns;
}

double OffboardLink::heartbeat_age_s(std::uint64_t now_ns) const {
  return heartbeat_since_ns_ && now_ns > *heartbeat_since_ns_
             ? static_cast<double>(now_ns - *heartbeat_since_ns_) * 1e-9
             : 0.0;
}

bool OffboardLink::link_ok(std::uint64_t now_ns) const {
  return have_status_ && phase_ != Phase::kRefused &&
         now_ns <= last_status_ns_ + config.status_timeout_ns;
}

bool OffboardLink::setpoints_allowed() const {
  return phase_ != Phase::kTakenOver && phase_ != Phase::kFallback && phase_ != Phase::kRefused;
}

bool OffboardLink::stopped_setpoints_allowed() const {
  // In offboard, not flying: disarmed, or disarmed or killed by the graph while PX4 still says
  // armed. Not while a re-entry switches an airborne PX4 back into offboard.
  return setpoints_allowed() && nav_state_ == Status::NAVIGATION_STATE_OFFBOARD &&
         !flying_allowed() && (!armed_ || stopped_by_graph_);
}

bool OffboardLink::graph_flies(std::uint64_t now_ns) const {
  return graph_armed_ && !watchdog_.stale(now_ns);
}

bool OffboardLink::flying_allowed() const {
  // A start reads PX4's state only from statuses heard since its CMD_ARM: one from before may be
  // an offboard PX4 has already left (for the fallback's Land, say).
  const bool flying_phase =
      phase_ == Phase::kActive || (phase_ == Phase::kStarting && airborne_start_ && seen_offboard_);
  return flying_phase && armed_ && nav_state_ == Status::NAVIGATION_STATE_OFFBOARD;
}

std::uint8_t OffboardLink::hal_failsafe() const {
  switch (phase_) {
    case Phase::kTakenOver:
      return msg::FAILSAFE_PILOT_TAKEOVER;
    case Phase::kFallback:
      return msg::FAILSAFE_FALLBACK_LAND;
    default:
      return msg::FAILSAFE_NONE;
  }
}

px4_msgs::msg::dds_::VehicleCommand_ OffboardLink::make(std::uint32_t command, float p1, float p2,
                                                        float p3) const {
  px4_msgs::msg::dds_::VehicleCommand_ vc{};
  vc.command = command;
  vc.param1 = p1;
  vc.param2 = p2;
  vc.param3 = p3;
  vc.param4 = 0.f;
  vc.param5 = 0.0;
  vc.param6 = 0.0;
  vc.param7 = 0.f;
  vc.target_system = config.target_system;
  vc.target_component = config.target_component;
  vc.source_system = config.source_system;
  vc.source_component = config.source_component;
  vc.confirmation = 0;
  vc.from_external = true;
  return vc;
}

void OffboardLink::send(const msg::Command& cmd, bool answer, Step step,
                        px4_msgs::msg::dds_::VehicleCommand_ vc, std::uint64_t now_ns,
                        Outbox& out) {
  pending_ = Pending{cmd, answer, step, vc.command, now_ns};
  out.commands.push_back(vc);
}

void OffboardLink::finish(std::uint8_t result, const std::string& reason, Outbox& out) {
  if (pending_ && pending_->answer) {
    out.acks.push_back(runtime::make_ack(pending_->cmd, responder_, result, reason));
  }
  pending_.reset();
}

void OffboardLink::refuse(const std::string& reason, Outbox& out) {
  if (phase_ == Phase::kRefused) return;
  stop_offering(Phase::kRefused);
  refusal_ = reason;
  finish(msg::ACK_REJECTED, reason, out);
  out.events.push_back("refusing PX4: " + reason);
}

void OffboardLink::on_actuator_command(std::uint64_t now_ns) {
  watchdog_.on_command(now_ns);
}

void OffboardLink::enter_fallback(std::uint64_t now_ns, Outbox& out, const char* why) {
  stop_offering(Phase::kFallback);
  // A graph command waiting on PX4 is overtaken by the fallback.
  finish(msg::ACK_FAILED, "overtaken by the stale-command fallback", out);
  msg::Command none{};
  if (config.fallback == StaleFallback::kLand) {
    send(none, false, Step::kFallbackMode, make(Cmd::VEHICLE_CMD_NAV_LAND, 0.f), now_ns, out);
    out.events.push_back(std::string(why) + ": setpoints stopped, PX4 commanded to Land");
  } else {
    send(none, false, Step::kFallbackMode,
         make(Cmd::VEHICLE_CMD_DO_SET_MODE, kCustomModeEnabled, kMainModeAuto, kAutoLoiter), now_ns,
         out);
    out.events.push_back(std::string(why) + ": setpoints stopped, PX4 commanded to Hold");
  }
}

void OffboardLink::on_tick(std::uint64_t now_ns, Outbox& out) {
  if (config.tick_period_ns > 0 && last_tick_ns_ &&
      now_ns >= *last_tick_ns_ + config.tick_period_ns + config.stall_excused_from_ns) {
    // A command read just before this tick, by a DDS thread that woke first, is already in the
    // watchdog and the excuse then stretches past it; that costs a dead graph at most one more
    // deadline, as any excuse does.
    const std::uint64_t late = now_ns - *last_tick_ns_ - config.tick_period_ns;
    watchdog_.excuse(late);
    ++stalls_;
    stalled_ns_ += late;
  }
  last_tick_ns_ = now_ns;
  if (pending_ && pending_->step == Step::kWarmUp &&
      heartbeat_age_s(now_ns) * 1e9 >= static_cast<double>(config.warmup_ns)) {
    // The link or PX4's imu may have gone during the warm-up.
    std::string why = not_ready_but_warm_up(now_ns);
    // The graph was flying when the arm came; disarmed or silent since, it has nothing to fly the
    // airborne PX4 with.
    if (why.empty() && airborne_start_ && !graph_flies(now_ns)) {
      why = "the graph's actuator_command went disarmed or stale during the warm-up";
    }
    if (!why.empty()) {
      finish(msg::ACK_REJECTED, why, out);
      abandon_start(now_ns, out, false);
    } else {
      const msg::Command cmd = pending_->cmd;
      send(cmd, true, Step::kSetMode,
           make(Cmd::VEHICLE_CMD_DO_SET_MODE, kCustomModeEnabled, kMainModeOffboard), now_ns, out);
    }
  }
  const bool warming = pending_ && pending_->step == Step::kWarmUp;
  const std::uint64_t wait_ns = config.ack_timeout_ns + (warming ? config.warmup_ns : 0);
  if (pending_ && now_ns > pending_->sent_ns + wait_ns) {
    const std::string what =
        warming ? fmt::format("the offboard heartbeat did not run {:.1f} s within {:.1f} s",
                              config.warmup_ns * 1e-9, wait_ns * 1e-9)
                : fmt::format("no VehicleCommandAck for command {} within {:.1f} s",
                              pending_->px4_command, config.ack_timeout_ns * 1e-9);
    const bool starting = phase_ == Phase::kStarting;
    const bool arming = pending_->step == Step::kArm;
    if (starting && !warming && flying_allowed() && link_ok(now_ns)) {
      // An airborne re-entry that PX4 already flies in offboard is done, answered or not: the
      // arm is a formality to an armed PX4, and the fallback would land a vehicle the graph flies.
      out.events.push_back(what + "; PX4 is armed in offboard: taken as armed");
      phase_ = Phase::kActive;
      finish(msg::ACK_ACCEPTED, "armed in PX4 offboard (PX4's answer was lost)", out);
    } else {
      out.events.push_back(what);
      finish(msg::ACK_FAILED, what, out);
      if (starting) abandon_start(now_ns, out, arming);
    }
  }
  if (flying_allowed() && watchdog_.stale(now_ns)) {
    enter_fallback(now_ns, out, "actuator_command stale");
  }
}

const char* OffboardLink::on_vehicle_status(const px4_msgs::msg::dds_::VehicleStatus_& s,
                                            std::uint64_t now_ns, Outbox& out) {
  const auto stamp_ns = px4_stamp_ns(s.timestamp);
  if (!stamp_ns) return "vehicle_status timestamp absurd";
  // After a silence as long as the link's timeout PX4 may have rebooted, its clock with it.
  if (!link_ok(now_ns)) {
    status_order_.restart();
    // Silent for twice that, the link itself was down (one status lost of PX4's 2 Hz is a gap of
    // about one timeout), and PX4 heard none of the heartbeat meanwhile either.
    if (have_status_ && now_ns >= last_status_ns_ + 2 * config.status_timeout_ns) {
      on_px4_restart(now_ns);
    }
  }
  if (const char* bad = msg::stamp_reason(status_order_.judge(*stamp_ns),
                                          "vehicle_status timestamp before the previous one")) {
    return bad;
  }
  status_order_.take(*stamp_ns);
  have_status_ = true;
  last_status_ns_ = now_ns;
  const bool was_armed = armed_;
  armed_ = s.arming_state == Status::ARMING_STATE_ARMED;
  // Disarmed, the stop is done: an arm after it (a pilot's) is not the graph's to stop.
  if (!armed_) stopped_by_graph_ = false;
  nav_state_ = s.nav_state;
  failsafe_ = s.failsafe;
  const bool offboard = nav_state_ == Status::NAVIGATION_STATE_OFFBOARD;
  if (phase_ == Phase::kConnecting && plausible_) {
    phase_ = Phase::kReady;
    out.events.push_back("PX4 connected");
    // Armed in offboard before this link sent anything: a flight this HAL did not start (it was
    // restarted in the air), whose setpoints PX4 holds with no one to change them. PX4 is given
    // the fallback's mode at once; an arm re-enters (an airborne re-entry) as after any fallback.
    if (armed_ && offboard) {
      enter_fallback(now_ns, out,
                     "PX4 connected armed in offboard, a flight this HAL did not start");
    }
  }
  if (phase_ == Phase::kStarting || phase_ == Phase::kActive) {
    if (offboard) seen_offboard_ = true;
    if (armed_) seen_armed_ = true;
  }
  const bool reentering = phase_ == Phase::kStarting && airborne_start_;
  if (phase_ == Phase::kActive && seen_armed_ && !armed_) {
    phase_ = Phase::kReady;
    out.events.push_back("PX4 disarmed");
  } else if ((phase_ == Phase::kActive || reentering) && seen_offboard_ && !offboard) {
    // Also during an airborne re-entry (the pilot switched back to offboard and away again, or
    // PX4 left it after DO_SET_MODE): it ends as a takeover, not with PX4 pulled into offboard
    // against the pilot a moment later.
    if (reentering) finish(msg::ACK_FAILED, "PX4 left offboard during the re-entry", out);
    stop_offering(Phase::kTakenOver);
    out.events.push_back(fmt::format(
        "PX4 left offboard{} (nav_state {}{}): setpoints stopped, re-entry needs CMD_ARM",
        reentering ? " during the re-entry" : "", nav_state_,
        failsafe_ ? ", PX4 failsafe" : ", pilot"));
  } else if ((phase_ == Phase::kTakenOver || phase_ == Phase::kFallback) && was_armed && !armed_) {
    out.events.push_back("PX4 disarmed after " + std::string(to_string(phase_)));
    phase_ = Phase::kReady;
  }
  return nullptr;
}

void OffboardLink::on_ack(const px4_msgs::msg::dds_::VehicleCommandAck_& ack, std::uint64_t now_ns,
                          Outbox& out, std::optional<std::uint64_t> ack_graph_ns) {
  if (!pending_ || ack.command != pending_->px4_command || !addressed_to_us(ack)) return;
  if (answers_earlier(ack_graph_ns, pending_->sent_ns)) return;
  if (ack.result == Ack::VEHICLE_CMD_RESULT_IN_PROGRESS) return;
  const bool ok = ack.result == Ack::VEHICLE_CMD_RESULT_ACCEPTED;
  const std::string result = px4_result_name(ack.result);
  switch (pending_->step) {
    case Step::kWarmUp:
      return;  // nothing was sent yet
    case Step::kSetMode:
      if (!ok) {
        finish(msg::ACK_REJECTED, "PX4 refused offboard mode: " + result, out);
        abandon_start(now_ns, out, false);
        return;
      }
      {
        const msg::Command cmd = pending_->cmd;
        send(cmd, true, Step::kArm, make(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, 1.f), now_ns, out);
      }
      return;
    case Step::kArm:
      if (!ok) {
        finish(msg::ACK_REJECTED, "PX4 refused to arm: " + result, out);
        abandon_start(now_ns, out, true);
        return;
      }
      // The graph has the deadline from now on to answer, unless it flies PX4 already (an
      // airborne re-entry): then its deadline runs on.
      if (!flying_allowed()) {
        watchdog_.reset();
        watchdog_.on_command(now_ns);
      }
      phase_ = Phase::kActive;
      out.events.push_back("armed in offboard");
      finish(msg::ACK_ACCEPTED, "armed in PX4 offboard", out);
      return;
    case Step::kDisarm:
      if (ok) {
        phase_ = Phase::kReady;
        stopped_by_graph_ = true;
      }
      finish(ok ? msg::ACK_ACCEPTED : msg::ACK_REJECTED,
             ok ? "disarmed" : "PX4 refused to disarm: " + result, out);
      return;
    case Step::kFallbackMode:
      out.events.push_back(std::string("PX4 answered the fallback command: ") + result);
      finish(ok ? msg::ACK_ACCEPTED : msg::ACK_FAILED, result, out);
      return;
  }
}

std::string OffboardLink::not_ready_but_warm_up(std::uint64_t now_ns) const {
  if (phase_ == Phase::kRefused) return refusal_;
  if (!link_ok(now_ns)) {
    return "no vehicle_status_v1 from PX4 (is the agent running, and is it PX4 1.16?)";
  }
  if (phase_ == Phase::kConnecting) return "PX4 data not yet checked";
  if (!sensors_fresh_) return "no sensor_combined from PX4: the graph would fly without an imu";
  return {};
}

std::string OffboardLink::not_ready(std::uint64_t now_ns) const {
  if (std::string why = not_ready_but_warm_up(now_ns); !why.empty()) return why;
  // The heartbeat is stopped (taken over, fallen back, PX4 flown by the pilot): the arm runs its
  // warm-up again.
  if (needs_reentry()) return {};
  // Armed in offboard, the warm-up is behind us whatever the heartbeat's age says.
  if (const double age = heartbeat_age_s(now_ns);
      phase_ != Phase::kActive && phase_ != Phase::kStarting &&
      age * 1e9 < static_cast<double>(config.warmup_ns)) {
    return fmt::format(
        "offboard heartbeat has run {:.2f} s; PX4 needs more than 1 s before offboard", age);
  }
  return {};
}

std::uint8_t OffboardLink::on_command(const msg::Command& cmd, std::uint64_t now_ns,
                                      std::string& reason, Outbox& out) {
  switch (cmd.kind) {
    case msg::CMD_ARM: {
      if (reason = not_ready(now_ns); !reason.empty()) return msg::ACK_REJECTED;
      if (pending_) {
        reason =
            pending_->step == Step::kWarmUp
                ? std::string("busy: the offboard heartbeat is warming up for a re-entry")
                : fmt::format("busy: waiting for PX4 to answer command {}", pending_->px4_command);
        return msg::ACK_REJECTED;
      }
      if (phase_ == Phase::kActive) {
        reason = "already armed in offboard";
        return msg::ACK_ACCEPTED;
      }
      // PX4 armed, flown by itself or a pilot: in offboard the graph's commands would fly it, and
      // a graph whose commands say disarmed (its controller refused this arm) would stop the
      // motors in the air.
      if (armed_ && !graph_flies(now_ns)) {
        reason =
            "PX4 is armed and flying, and the graph's actuator_command is disarmed or stale: "
            "nothing would fly it in offboard";
        return msg::ACK_REJECTED;
      }
      const bool reentry = needs_reentry();
      start_from_ = phase_;
      // Killed or disarmed by the graph, PX4 still saying armed is not flying.
      airborne_start_ = armed_ && !stopped_by_graph_;
      phase_ = Phase::kStarting;
      stopped_by_graph_ = false;
      seen_offboard_ = false;
      seen_armed_ = false;
      if (reentry) {
        // The heartbeat stopped with the setpoints; PX4 offers offboard again once it has heard
        // it long enough, and on_tick then sends DO_SET_MODE.
        pending_ = Pending{cmd, true, Step::kWarmUp, 0, now_ns};
        reason =
            "restarting the offboard heartbeat; PX4 switches to offboard once it has run, "
            "then arms";
        return msg::ACK_IN_PROGRESS;
      }
      send(cmd, true, Step::kSetMode,
           make(Cmd::VEHICLE_CMD_DO_SET_MODE, kCustomModeEnabled, kMainModeOffboard), now_ns, out);
      reason = "switching PX4 to offboard, then arming";
      return msg::ACK_IN_PROGRESS;
    }
    case msg::CMD_DISARM:
    case msg::CMD_KILL: {
      const bool kill = cmd.kind == msg::CMD_KILL || cmd.param[0] == kForceDisarm;
      // A plain disarm waits while PX4 answers an earlier 400, a disarm's command number. A
      // disarm already on its way (a kill, most likely) is not overtaken, which would answer it
      // FAILED though PX4 was sent it, and take its force away. An arm's ACCEPTED taken for the
      // disarm's would report the vehicle disarmed and, in the air, stop its motors; that answer
      // takes milliseconds.
      if (!kill && pending_ && pending_->px4_command == Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM) {
        reason = pending_->step == Step::kDisarm
                     ? "busy: a disarm already waits for PX4's answer"
                     : "busy: PX4 is answering the arm, under a disarm's command number; a kill "
                       "stops at once";
        return msg::ACK_REJECTED;
      }
      // A kill does not wait: it stops the motors (NaN) at once and tells PX4, whether or not it
      // is heard: a vehicle_status gone quiet (a saturated or one-way link) is no reason to keep
      // them running. An arm still in its DO_SET_MODE step is overtaken. A plain disarm in flight
      // is PX4's to judge (commander refuses it unless landed), so the graph's setpoints flow until
      // PX4 accepts it: cut at once, a refused disarm would drop the vehicle.
      // The graph already flies this airborne re-entry: the disarm is judged as in flight, the
      // setpoints flowing until PX4 accepts it, not answered with the fallback's Land.
      const bool flying_start = !kill && phase_ == Phase::kStarting && flying_allowed();
      if (flying_start) {
        finish(msg::ACK_ACCEPTED, "flying in PX4 offboard", out);
        phase_ = Phase::kActive;
      } else {
        finish(msg::ACK_FAILED, "overtaken by a disarm", out);
      }
      if (kill) {
        if (phase_ == Phase::kStarting || phase_ == Phase::kActive) phase_ = Phase::kReady;
        stopped_by_graph_ = true;
      } else if (phase_ == Phase::kStarting) {
        // Overtaken before PX4 accepted offboard (the arm's step waits, above), the start ends
        // as if it had failed; PX4 judges the disarm.
        abandon_start(now_ns, out, false);
      }
      send(cmd, true, Step::kDisarm,
           make(Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM, 0.f, kill ? kForceDisarm : 0.f), now_ns,
           out);
      reason = kill ? "force disarm sent to PX4" : "disarm sent to PX4";
      if (!link_ok(now_ns)) reason += " (no vehicle_status heard from it lately)";
      return msg::ACK_IN_PROGRESS;
    }
    default:
      reason = "not a HAL command";
      return msg::ACK_UNSUPPORTED;
  }
}

}  // namespace omni::hal_px4
