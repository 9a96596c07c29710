#include "omni/hal_px4/hal_px4_service.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "omni/bus/topics.hpp"
#include "omni/msg/stamp_rules.hpp"

#include "omni/hal_px4/px4_input_checks.hpp"
#include "omni/hal_sim/actuator_test.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace omni::hal_px4 {

namespace {

// In real time the link ticks at this period; how late a tick comes is how the link tells
// that this process stood still.
constexpr auto kTickPeriod = std::chrono::milliseconds(5);
// Lockstep: an unanswered imu is said again this often, as omni-hal-sim does (its step_repeat).
constexpr auto kStepRepeat = std::chrono::milliseconds(10);
// VEHICLE_CMD_ACTUATOR_TEST's param5 names PX4's own output functions from 1000 on.
constexpr int kPx4OwnFunction = 1000;

LinkConfig ticked(LinkConfig link, bool lockstep) {
  if (!lockstep) link.tick_period_ns = std::chrono::nanoseconds(kTickPeriod).count();
  return link;
}

std::int64_t realtime_minus_monotonic_ns() {
  timespec rt{};
  timespec mono{};
  clock_gettime(CLOCK_REALTIME, &rt);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  return (static_cast<std::int64_t>(rt.tv_sec) - mono.tv_sec) * 1'000'000'000LL +
         (static_cast<std::int64_t>(rt.tv_nsec) - mono.tv_nsec);
}

const char* method_name(Px4Clock::Method m) {
  switch (m) {
    case Px4Clock::Method::kNone:
      return "none";
    case Px4Clock::Method::kArrival:
      return "arrival (no TimesyncStatus yet)";
    case Px4Clock::Method::kTimesync:
      return "PX4 TimesyncStatus";
    case Px4Clock::Method::kLockstep:
      return "lockstep (PX4 time is the graph clock)";
  }
  return "?";
}

}  // namespace

HalPx4Service::HalPx4Service(bus::Node& node, runtime::HealthReporter& health,
                             const model::VehicleSpec& vehicle, HalPx4Options options)
    : node_(node),
      health_(health),
      options_(std::move(options)),
      mapping_(vehicle),
      gate_(vehicle),
      link_(ticked(options_.link, options_.lockstep), options_.name),
      topics_(options_.px4_namespace),
      heartbeat_pub_(node.publish(topics_.offboard_control_mode)),
      motors_pub_(node.publish(topics_.actuator_motors)),
      servos_pub_(node.publish(topics_.actuator_servos)),
      vehicle_command_pub_(node.publish(topics_.vehicle_command)),
      visual_odometry_pub_(node.publish(topics_.vehicle_visual_odometry)),
      imu_pub_(node.publish(bus::topics::imu)),
      feedback_pub_(node.publish(bus::topics::actuator_feedback)),
      status_pub_(node.publish(bus::topics::hal_status)),
      ack_pub_(node.publish(bus::topics::command_ack)),
      commands_(options_.name, &health) {
  node.subscribe(topics_.sensor_combined,
                 [this](const px4::SensorCombined_& s) { on_sensor_combined(s); });
  node.subscribe(topics_.vehicle_status,
                 [this](const px4::VehicleStatus_& s) { on_vehicle_status(s); });
  if (options_.lockstep) clock_.use_lockstep();
  node.subscribe(topics_.vehicle_command_ack, [this](const px4::VehicleCommandAck_& a) {
    OffboardLink::Outbox out;
    const std::uint64_t now = now_ns();
    const std::optional<std::uint64_t> ack_graph_ns =
        clock_.synchronised() && a.timestamp != 0
            ? std::optional<std::uint64_t>(clock_.to_graph_ns(a.timestamp))
            : std::nullopt;
    // The link judges its own acks' addressee; the actuator test's is judged here, as its own,
    // and by the link's rule for an ack older than the command (a kill's release, answered late).
    if (actuator_test_ && link_.addressed_to_us(a) &&
        a.command == px4_msgs::msg::VehicleCommand_Constants::VEHICLE_CMD_ACTUATOR_TEST &&
        !OffboardLink::answers_earlier(ack_graph_ns, actuator_test_->sent_ns)) {
      const bool ok =
          a.result == px4_msgs::msg::VehicleCommandAck_Constants::VEHICLE_CMD_RESULT_ACCEPTED;
      if (ok) note_test_running(*actuator_test_, now, true);
      out.acks.push_back(runtime::make_ack(
          actuator_test_->cmd, options_.name, ok ? msg::ACK_ACCEPTED : msg::ACK_REJECTED,
          ok ? "" : std::string("PX4: ") + px4_result_name(a.result)));
      actuator_test_.reset();
      return flush(out, now);
    }
    link_.on_ack(a, now, out, ack_graph_ns);
    flush(out, now);
  });
  node.subscribe(topics_.timesync_status, [this](const px4::TimesyncStatus_& t) {
    if (const auto bad = check_timesync(t)) return reject_input(*bad);
    clock_.on_timesync(t, realtime_minus_monotonic_ns());
  });
  node.subscribe(topics_.battery_status, [this](const px4::BatteryStatus_& b) {
    if (const auto bad = battery_.on_status(b, now_ns())) reject_input(*bad);
  });
  node.subscribe(topics_.vehicle_odometry,
                 [this](const px4::VehicleOdometry_& o) { plausibility_.on_vehicle_odometry(o); });
  node.subscribe(bus::topics::actuator_command,
                 [this](const msg::ActuatorCommand& c) { on_actuator_command(c); });
  node.subscribe(bus::topics::command, [this](const msg::Command& c) { on_command(c); });
  if (options_.forward_mocap || options_.lockstep) {
    node.subscribe(bus::topics::mocap_pose, [this](const msg::MocapPose& p) { on_mocap(p); });
  }
  // Faster than the heartbeat so its period holds to a few ms. In lockstep time is data time:
  // each SensorCombined ticks instead.
  if (!options_.lockstep) {
    node.executor().add_timer(kTickPeriod, [this] { on_tick(); });
  } else {
    node.executor().add_timer(kStepRepeat / 2, [this] { repeat_unanswered_step(); });
  }
  link_.set_sensors_fresh(sensors_fresh(now_ns()));
  publish_status(now_ns());
}

std::uint64_t HalPx4Service::now_ns() const {
  return options_.lockstep ? data_now_ns_ : runtime::monotonic_ns();
}

bool HalPx4Service::sensors_fresh(std::uint64_t now_ns) const {
  return options_.lockstep ||
         (sensor_heard_ns_ != 0 && now_ns <= sensor_heard_ns_ + kSensorSilence_ns);
}

void HalPx4Service::send_ack(const msg::CommandAck& ack) {
  commands_.remember(ack);
  ack_pub_.write(ack);
}

void HalPx4Service::flush(OffboardLink::Outbox& out, std::uint64_t now_ns) {
  for (auto& vc : out.commands) {
    vc.timestamp = clock_.valid() ? clock_.to_px4_us(now_ns) : 0;
    vehicle_command_pub_.write(vc);
  }
  for (const auto& ack : out.acks) send_ack(ack);
  for (const auto& e : out.events) spdlog::info("{}", e);
  if (!out.events.empty() || !out.acks.empty()) publish_status(now_ns);
}

void HalPx4Service::on_tick() {
  const std::uint64_t now = now_ns();
  OffboardLink::Outbox out;
  if (link_.heartbeat_due(now)) {
    px4::OffboardControlMode_ hb{};
    hb.timestamp = clock_.valid() ? clock_.to_px4_us(now) : 0;
    hb.direct_actuator = true;
    heartbeat_pub_.write(hb);
    link_.heartbeat_sent(now);
  }
  if (plausibility_.verdict() == Px4Plausibility::Verdict::kImplausible) {
    link_.refuse(plausibility_.reason(), out);
  }
  link_.on_tick(now, out);
  stall_report_.update(link_.stalls(), link_.stalled_ns());
  if (link_.stalled_ns() != stalled_seen_ns_) {
    // The HAL's own stall: the samples PX4 sent meanwhile wait in its reader, unread. It is
    // excused for its length, and only for an IMU that was flowing: a lost one stays lost.
    if (sensors_were_fresh_) {
      sensor_heard_ns_ = std::min(sensor_heard_ns_ + (link_.stalled_ns() - stalled_seen_ns_), now);
    }
    stalled_seen_ns_ = link_.stalled_ns();
  }
  // Every tick, so the link's readiness (hal_status's `ready`) follows the IMU between commands.
  const bool fresh = sensors_fresh(now);
  link_.set_sensors_fresh(fresh);
  if (fresh != sensors_were_fresh_) {
    sensors_were_fresh_ = !sensors_were_fresh_;
    if (sensors_were_fresh_) {
      spdlog::info("sensor_combined flows: the graph has its imu");
    } else {
      // Flying, the graph then starves and the command deadline hands the vehicle to PX4.
      spdlog::warn("sensor_combined silent for {} ms: no imu for the graph, not ready",
                   kSensorSilence_ns / 1'000'000);
    }
    publish_status(now);
  }
  if (battery_.fell_silent(now)) {
    // The graph's low-battery failsafe then no longer acts on an old charge; PX4's own still
    // reads its monitor. No sag compensation without a scale.
    spdlog::warn("battery_status silent for {} s: the battery is reported unknown",
                 BatteryMonitor::kSilenceNs / 1'000'000'000);
  }
  // Disarmed in offboard: stopped motors at the heartbeat rate, so PX4's outputs see NaN
  // (stopped) rather than nothing. Flying: setpoints go out per command. Outside offboard
  // nothing: PX4 would take them beside its own allocator's.
  if (!options_.lockstep && link_.stopped_setpoints_allowed() &&
      now >= last_setpoint_ns_ + options_.link.heartbeat_period_ns) {
    px4::ActuatorMotors_ motors{};
    px4::ActuatorServos_ servos{};
    mapping_.map_stopped(motors, servos);
    publish_setpoints(motors, servos, now);
  }
  if (actuator_test_ && now > actuator_test_->sent_ns + options_.link.ack_timeout_ns) {
    out.acks.push_back(runtime::make_ack(actuator_test_->cmd, options_.name, msg::ACK_FAILED,
                                         "PX4 did not answer"));
    // Its ack may be what was lost: held as running, so an arm waits and a kill releases it.
    note_test_running(*actuator_test_, now, false);
    actuator_test_.reset();
  }
  flush(out, now);
  if (now >= last_status_pub_ns_ + 100'000'000) publish_status(now);
  if (clock_.method() != logged_method_) {
    logged_method_ = clock_.method();
    spdlog::info("PX4 time to graph time by {}", method_name(logged_method_));
  }
}

void HalPx4Service::publish_setpoints(const px4::ActuatorMotors_& motors_in,
                                      const px4::ActuatorServos_& servos_in, std::uint64_t now_ns) {
  px4::ActuatorMotors_ motors = motors_in;
  px4::ActuatorServos_ servos = servos_in;
  motors.timestamp = clock_.valid() ? clock_.to_px4_us(now_ns) : 0;
  servos.timestamp = motors.timestamp;
  servos.timestamp_sample = motors.timestamp_sample;
  motors_pub_.write(motors);
  servos_pub_.write(servos);
  last_setpoint_ns_ = now_ns;
}

void HalPx4Service::on_sensor_combined(const px4::SensorCombined_& s) {
  const std::uint64_t now = runtime::monotonic_ns();
  plausibility_.on_sensor_combined(s, now);
  note_plausibility_restart();
  if (plausibility_.verdict() == Px4Plausibility::Verdict::kImplausible) return;
  if (plausibility_.verdict() == Px4Plausibility::Verdict::kPlausible) link_.plausible();
  // A clock gone back after a silence as long as the link's timeout is PX4 rebooted (from the
  // ground station, after a parameter change): the order starts again and PX4's clock is learnt
  // again, where before every later sample was refused as old. A stamp gone forward keeps the
  // order, so one from the far future still needs the samples after it to agree.
  if (!options_.lockstep && sensor_heard_ns_ != 0 &&
      now > sensor_heard_ns_ + options_.link.status_timeout_ns) {
    const std::uint64_t last_us = sensor_order_.last_ns() / 1000;
    if (s.timestamp != 0 && s.timestamp < last_us) {
      clock_.on_px4_restart();
      battery_.on_px4_restart();
      link_.on_px4_restart(now);
      sensor_order_.restart();
      spdlog::warn(
          "sensor_combined timestamp went back {:.1f} s after {} ms without a sample taken: PX4 "
          "restarted, its clock is learnt again",
          static_cast<double>(last_us - s.timestamp) * 1e-6, (now - sensor_heard_ns_) / 1'000'000);
    }
  }
  if (const auto bad = check_sensor_combined(s, sensor_order_)) return reject_input(*bad);
  sensor_order_.take(*px4_stamp_ns(s.timestamp));  // checked above
  sensor_heard_ns_ = now;
  clock_.on_arrival(s.timestamp, now);
  if (options_.lockstep) {
    // The emulator moves on without our answer only after its step timeout: a step lost.
    if (awaiting_answer_us_ != 0 && answered_once_) ++missed_steps_;
    awaiting_answer_us_ = s.timestamp;
    data_now_ns_ = clock_.to_graph_ns(s.timestamp);
  }
  msg::Imu imu{};
  imu.hdr.stamp_ns = clock_.to_graph_ns(s.timestamp);
  imu.hdr.origin_ns = imu.hdr.stamp_ns;
  imu.hdr.seq = ++imu_seq_;
  imu.hdr.clock_id = options_.clock_id;
  // Lockstep rule 2 (DESIGN.md §5): the imu names the last pose sent with it, which the
  // emulator publishes before the SensorCombined of the same step.
  imu.mocap_seq = options_.lockstep ? last_mocap_seq_ : 0;
  for (int i = 0; i < 3; ++i) {
    imu.gyro_frd_rad_s[i] = s.gyro_rad[i];
    imu.accel_frd_m_s2[i] = s.accelerometer_m_s2[i];
  }
  recent_[recent_next_] = {imu.hdr.stamp_ns, s.timestamp};
  recent_next_ = (recent_next_ + 1) % recent_.size();
  imu_pub_.write(imu);
  last_imu_stamp_ns_ = imu.hdr.stamp_ns;
  if (options_.lockstep) {
    last_imu_ = imu;
    imu_written_ = std::chrono::steady_clock::now();
    on_tick();
  }
}

void HalPx4Service::repeat_unanswered_step() {
  if (awaiting_answer_us_ == 0 || !answered_once_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - imu_written_ < kStepRepeat) return;
  imu_pub_.write(last_imu_);
  imu_written_ = now;
  repeat_log_.warn("a step went unanswered for {} ms and was said again ({} so far)",
                   kStepRepeat / std::chrono::milliseconds(1), ++step_repeats_);
}

void HalPx4Service::on_vehicle_status(const px4::VehicleStatus_& s) {
  const std::uint64_t now = now_ns();
  plausibility_.on_vehicle_status(s, runtime::monotonic_ns());
  note_plausibility_restart();
  if (plausibility_.verdict() == Px4Plausibility::Verdict::kPlausible) link_.plausible();
  if (const auto bad = check_vehicle_status(s)) return reject_input(*bad);
  OffboardLink::Outbox out;
  const auto before = link_.phase();
  if (const char* late = link_.on_vehicle_status(s, now, out)) return reject_input(late);
  if (link_.phase() != before && link_.phase() != OffboardLink::Phase::kActive) gate_.reset();
  flush(out, now);
}

void HalPx4Service::note_plausibility_restart() {
  if (plausibility_.restarts() == plausibility_restarts_seen_) return;
  plausibility_restarts_seen_ = plausibility_.restarts();
  spdlog::warn(
      "PX4's timestamps went back after a silence while its data was being checked: PX4 "
      "restarted, the check starts over");
}

void HalPx4Service::reject_input(const std::string& why) {
  health_.count_rejected();
  input_log_.warn("input rejected: {}", why);
}

std::uint64_t HalPx4Service::px4_sample_for(std::uint64_t origin_ns) const {
  for (const auto& p : recent_) {
    if (p.graph_ns == origin_ns && p.px4_us != 0) return p.px4_us;
  }
  return clock_.to_px4_us(origin_ns);
}

void HalPx4Service::on_actuator_command(const msg::ActuatorCommand& cmd) {
  if (commands_heard_.repeat(cmd.hdr) && options_.lockstep) return;
  const std::uint64_t now = now_ns();
  const std::uint64_t wall_now = runtime::monotonic_ns();
  health_.count_loop();
  // An answer can name no sample newer than the last imu out.
  const auto verdict = gate_.offer(cmd, options_.clock_id, hal_time_ns(now));
  if (verdict != hal_sim::ActuatorCommandGate::Verdict::kAccepted) {
    ++rejected_commands_;
    health_.count_rejected();
    reject_log_.warn("actuator_command rejected ({}): {}", hal_sim::to_string(verdict),
                     gate_.last_reason());
    return;
  }
  // A command is as fresh as the sample it answers, as omni-hal-sim judges it: a pipeline that
  // lags behind keeps answering, and its arrivals alone would hold the deadline off for as long
  // as the backlog lasts. The mapped stamp may run a little ahead of this host's clock.
  link_.on_actuator_command(std::min(now, cmd.hdr.origin_ns));
  link_.set_graph_armed(cmd.armed);
  if (options_.lockstep && link_.setpoints_allowed() && !link_.flying_allowed()) {
    // Lockstep: every step is answered, with stopped motors while not flying.
    px4::ActuatorMotors_ motors{};
    px4::ActuatorServos_ servos{};
    mapping_.map_stopped(motors, servos);
    motors.timestamp_sample = px4_sample_for(cmd.hdr.origin_ns);
    if (motors.timestamp_sample == awaiting_answer_us_) awaiting_answer_us_ = 0;
    answered_once_ = true;
    publish_setpoints(motors, servos, now);
    return;
  }
  if (!link_.flying_allowed()) return;
  px4::ActuatorMotors_ motors{};
  px4::ActuatorServos_ servos{};
  mapping_.map(gate_.in_force(), true, battery_.scale(), motors, servos);
  motors.timestamp_sample = px4_sample_for(cmd.hdr.origin_ns);
  if (options_.lockstep) {
    if (motors.timestamp_sample == awaiting_answer_us_) awaiting_answer_us_ = 0;
    answered_once_ = true;
  }
  publish_setpoints(motors, servos, now);
  // Real time: stamps are CLOCK_MONOTONIC, so this is the whole loop's latency. Lockstep stamps
  // are sim time, which says nothing about latency.
  if (!options_.lockstep && wall_now > cmd.hdr.origin_ns) {
    health_.record_latency_ns(wall_now - cmd.hdr.origin_ns);
  }

  // No ESC telemetry on this path: the feedback is what was sent, mapped back.
  msg::ActuatorFeedback fb{};
  fb.hdr = msg::answering(cmd.hdr, ++feedback_seq_);
  fb.rotor_count = static_cast<std::uint8_t>(mapping_.rotor_count());
  for (std::size_t i = 0; i < mapping_.rotor_count(); ++i) {
    fb.thrust_n[i] = mapping_.thrust_from_motor_control(i, motors.control[mapping_.motor_output(i)],
                                                        battery_.scale());
    fb.tilt_rad[i] = mapping_.tilt_from_servo_control(i, servos.control[mapping_.servo_output(i)]);
  }
  fb.measured = false;
  feedback_pub_.write(fb);
}

void HalPx4Service::on_command(const msg::Command& cmd) {
  const std::uint64_t now = now_ns();
  // A repeat is answered as before (an arm said again must not reach PX4 a second time).
  const auto send = [&](const msg::CommandAck& a) { ack_pub_.write(a); };
  if (commands_.repeats(cmd, send) || commands_.refuses(cmd, send)) return;
  if (cmd.kind == msg::CMD_ACTUATOR_TEST && on_actuator_test(cmd, now)) return;
  if (cmd.kind == msg::CMD_ARM && runtime::addressed_to(cmd, options_.name) &&
      actuator_test_running(now)) {
    send_ack(
        runtime::make_ack(cmd, options_.name, msg::ACK_REJECTED, hal_sim::kArmDuringActuatorTest));
    return;
  }
  if (cmd.kind == msg::CMD_KILL && runtime::addressed_to(cmd, options_.name)) {
    release_actuator_tests(now);
  }
  OffboardLink::Outbox out;
  std::string reason;
  link_.set_sensors_fresh(sensors_fresh(now));
  const auto judge = [&](const msg::Command& c, const char*& r) {
    const std::uint8_t result = link_.on_command(c, now, reason, out);
    r = reason.c_str();
    return result;
  };
  if (auto ack = runtime::answer_command(cmd, options_.name, judge)) send_ack(*ack);
  if (!link_.flying_allowed()) gate_.reset();
  flush(out, now);
}

// omnictl actuator-test (props off): param[0] rotor index of the vehicle file, param[1] the
// value (motor: thrust fraction 0..1; servo: tilt, rad), param[2] kind (0 motor, 1 servo),
// param[3] duration, s. It becomes PX4's own actuator test, VEHICLE_CMD_ACTUATOR_TEST (310:
// param1 value -1..1 or 0..1 for motors, param2 timeout s, param5 output function, PX4's own
// number plus 1000: Motor1 = 1101, Servo1 = 1201, since below 1000 commander reads MAVLink's
// ACTUATOR_OUTPUT_FUNCTION (Motor1 = 1, Servo1 = 33) and refuses 101 as UNSUPPORTED;
// Commander::handleCommandActuatorTest, src/lib/mixer_module/actuator_test.cpp), on the output
// the vehicle file names, so motor order, servo direction and trim are checked through the same
// mapping as flight. Refused while flying or about to: PX4 itself refuses it armed. False when
// the command is not addressed to this HAL (another service answers it).
bool HalPx4Service::on_actuator_test(const msg::Command& cmd, std::uint64_t now) {
  if (!runtime::addressed_to(cmd, options_.name)) return true;
  const auto answer = [&](std::uint8_t result, const std::string& why) {
    send_ack(runtime::make_ack(cmd, options_.name, result, why));
    return true;
  };
  // The vehicle's state first: "disarm first" matters more than what is wrong with the request.
  if (link_.px4_armed() || link_.phase() == OffboardLink::Phase::kStarting ||
      link_.phase() == OffboardLink::Phase::kActive) {
    return answer(msg::ACK_REJECTED, "armed for flight: disarm first");
  }
  if (link_.phase() == OffboardLink::Phase::kConnecting ||
      link_.phase() == OffboardLink::Phase::kRefused) {
    return answer(msg::ACK_REJECTED,
                  std::string("PX4 not ready (") + to_string(link_.phase()) + ")");
  }
  if (actuator_test_) return answer(msg::ACK_REJECTED, "an actuator test is still waiting for PX4");
  // What the request asks is judged after the state: refused for it, the command is a bad input.
  const auto bad_request = [&](const std::string& why) {
    commands_.count_bad_request(cmd, why);
    return answer(msg::ACK_REJECTED, why);
  };
  std::string bad;
  const auto request = hal_sim::read_actuator_test(cmd, mapping_.rotor_count(), bad);
  if (!request) return bad_request(bad);
  const std::size_t rotor = request->rotor;
  float control = 0.f;
  int function = 0;
  if (!request->servo) {
    control = static_cast<float>(request->value);
    function = kPx4OwnFunction + 101 + mapping_.motor_output(rotor);
  } else {
    if (!mapping_.tilt_within_range(rotor, request->value)) {
      return bad_request("tilt beyond the servo range of the vehicle file");
    }
    control = mapping_.servo_control(rotor, request->value);
    function = kPx4OwnFunction + 201 + mapping_.servo_output(rotor);
  }
  send_actuator_test(control, static_cast<float>(request->duration_s), function, now);
  actuator_test_ = PendingTest{cmd, now, function,
                               static_cast<std::uint64_t>(std::llround(request->duration_s * 1e9))};
  spdlog::info("actuator test: {} {} (output function {}) = {} for {} s",
               request->servo ? "servo" : "motor", rotor, function, control, request->duration_s);
  send_ack(runtime::make_ack(cmd, options_.name, msg::ACK_IN_PROGRESS, "sent to PX4"));
  return true;
}

void HalPx4Service::send_actuator_test(float value, float timeout_s, int function,
                                       std::uint64_t now) {
  px4::VehicleCommand_ vc{};
  vc.timestamp = clock_.valid() ? clock_.to_px4_us(now) : 0;
  vc.command = px4_msgs::msg::VehicleCommand_Constants::VEHICLE_CMD_ACTUATOR_TEST;
  vc.param1 = value;
  vc.param2 = timeout_s;
  vc.param5 = static_cast<float>(function);
  vc.target_system = options_.link.target_system;
  vc.target_component = options_.link.target_component;
  vc.source_system = options_.link.source_system;
  vc.source_component = options_.link.source_component;
  vc.from_external = true;
  vehicle_command_pub_.write(vc);
}

void HalPx4Service::forget_finished_tests(std::uint64_t now) {
  std::erase_if(running_tests_, [&](const RunningTest& t) { return now >= t.end_ns; });
}

void HalPx4Service::note_test_running(const PendingTest& test, std::uint64_t now, bool confirmed) {
  // PX4 keeps one timeout for every output under test (ActuatorTest::_next_timeout): each test it
  // accepts moves all of them to its own end. One it may or may not have had can only be taken
  // to make them last longer. Those already over stay over.
  forget_finished_tests(now);
  const std::uint64_t end = now + test.duration_ns;
  std::erase_if(running_tests_, [&](const RunningTest& t) { return t.function == test.function; });
  for (RunningTest& t : running_tests_) t.end_ns = confirmed ? end : std::max(t.end_ns, end);
  running_tests_.push_back({test.function, end});
}

bool HalPx4Service::actuator_test_running(std::uint64_t now) const {
  return actuator_test_.has_value() ||
         std::any_of(running_tests_.begin(), running_tests_.end(),
                     [&](const RunningTest& t) { return now < t.end_ns; });
}

void HalPx4Service::release_actuator_tests(std::uint64_t now) {
  // PX4 may accept a test still on its way, so its output is released too.
  if (actuator_test_) {
    note_test_running(*actuator_test_, now, false);
    send_ack(runtime::make_ack(actuator_test_->cmd, options_.name, msg::ACK_FAILED,
                               "stopped by a kill before PX4 answered"));
    actuator_test_.reset();
  }
  forget_finished_tests(now);
  for (const RunningTest& t : running_tests_) {
    // Commander::handleCommandActuatorTest: a timeout of 0 is ACTION_RELEASE_CONTROL.
    send_actuator_test(std::numeric_limits<float>::quiet_NaN(), 0.f, t.function, now);
    spdlog::warn("actuator test on output function {} released by the kill", t.function);
  }
  running_tests_.clear();
}

void HalPx4Service::on_mocap(const msg::MocapPose& pose) {
  if (options_.lockstep && pose.hdr.clock_id == options_.clock_id &&
      pose.hdr.seq > last_mocap_seq_) {
    last_mocap_seq_ = pose.hdr.seq;
  }
  if (!options_.forward_mocap) return;
  // An untracked body's pose is not a measurement, nor an error (the estimator's rule).
  if (!clock_.valid() || !pose.tracking_valid || last_imu_stamp_ns_ == 0) return;
  if (const auto bad = check_mocap_pose(pose, options_.mocap_limits)) return reject_input(*bad);
  // The estimator's rules too: a pose on another clock (another mocap source, a process left from
  // another run) would reach EKF2 stamped on the wrong time base, and one out of order is old.
  if (pose.hdr.clock_id != options_.clock_id) {
    return reject_input("mocap_pose clock_id is not the HAL's");
  }
  // Ahead of the HAL's time by more than the estimator allows, one pose taken would make every
  // later one look old, and EKF2 would lose vision until a restart. The HAL's time, not only its
  // newest imu's: EKF2 has an imu of its own, and a sensor_combined late over DDS is no reason
  // to keep good poses from it.
  if (pose.hdr.stamp_ns > hal_time_ns(now_ns()) + options_.max_pose_lead_ns) {
    return reject_input("mocap_pose stamped too far ahead of the imu");
  }
  if (const char* late = msg::stamp_reason(mocap_order_.judge(pose.hdr.stamp_ns),
                                           "mocap_pose stamp not increasing")) {
    return reject_input(late);
  }
  mocap_order_.take(pose.hdr.stamp_ns);
  px4::VehicleOdometry_ o{};
  const std::uint64_t now = now_ns();
  o.timestamp = clock_.to_px4_us(now);
  o.timestamp_sample = clock_.to_px4_us(pose.hdr.stamp_ns);
  o.pose_frame = px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_NED;
  for (int i = 0; i < 3; ++i) o.position[i] = static_cast<float>(pose.position_ned_m[i]);
  // Within the tolerance the estimator allows, yet EKF2 takes q as a rotation: normalised here.
  const auto& q = pose.attitude_wxyz;
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) o.q[i] = static_cast<float>(q[i] / qn);  // PX4: w first
  o.velocity_frame = px4_msgs::msg::VehicleOdometry_Constants::VELOCITY_FRAME_UNKNOWN;
  const float nan = std::nanf("");
  o.velocity = {nan, nan, nan};
  o.angular_velocity = {nan, nan, nan};
  const float var = static_cast<float>(std::max(pose.mean_error_m, 1e-3));
  o.position_variance = {var * var, var * var, var * var};
  o.orientation_variance = {nan, nan, nan};
  o.velocity_variance = {nan, nan, nan};
  // PX4's quality is 0..100 (0 = invalid); the mocap's residual sets it.
  o.quality = static_cast<std::int8_t>(std::clamp(100.0 - pose.mean_error_m * 1000.0, 1.0, 100.0));
  visual_odometry_pub_.write(o);
}

msg::HalStatus HalPx4Service::status(std::uint64_t now_ns) const {
  msg::HalStatus s{};
  s.hdr.stamp_ns = now_ns;
  s.hdr.origin_ns = now_ns;
  s.hdr.clock_id = options_.clock_id;
  s.hal_kind = msg::HAL_PX4;
  s.ready = link_.not_ready(now_ns).empty();
  s.armed = link_.px4_armed();
  s.link_ok = link_.link_ok(now_ns);
  s.lockstep = options_.lockstep;
  s.missed_steps = missed_steps_;
  s.on_ground = !link_.px4_armed();
  s.failsafe = link_.hal_failsafe();
  if (s.failsafe == msg::FAILSAFE_NONE &&
      (link_.phase() == OffboardLink::Phase::kActive || link_.flying_allowed()) && !s.link_ok) {
    s.failsafe = msg::FAILSAFE_LINK_LOST;
  }
  s.battery_v = battery_.voltage_v();
  s.battery_remaining = battery_.remaining();
  s.rejected_commands = rejected_commands_;
  s.rotor_count = static_cast<std::uint8_t>(mapping_.rotor_count());
  return s;
}

void HalPx4Service::publish_status(std::uint64_t now_ns) {
  msg::HalStatus s = status(now_ns);
  s.hdr.seq = ++status_seq_;
  status_pub_.write(s);
  last_status_pub_ns_ = now_ns;
  const bool sensors = link_.sensors_fresh();
  const bool degraded = s.failsafe != msg::FAILSAFE_NONE || !s.link_ok || !sensors;
  health_.set_state(link_.phase() == OffboardLink::Phase::kRefused
                        ? msg::SERVICE_ERROR
                        : (degraded ? msg::SERVICE_DEGRADED : msg::SERVICE_OK),
                    fmt::format("px4 {}{}{}", to_string(link_.phase()),
                                sensors ? "" : ", no sensor_combined", stall_report_.detail()));
  if (link_.phase() == OffboardLink::Phase::kRefused) health_.set_error(link_.refusal());
}

}  // namespace omni::hal_px4
