#include "omni/hal_px4/hal_px4_service.hpp"

#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "omni/bus/topics.hpp"
#include "omni/msg/stamp_rules.hpp"

#include "omni/hal_px4/px4_input_checks.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/monotonic_clock.hpp"

namespace omni::hal_px4 {

namespace {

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
      link_(options_.link, "hal-px4"),
      topics_(options_.px4_namespace),
      heartbeat_pub_(node.publish(topics_.offboard_control_mode)),
      motors_pub_(node.publish(topics_.actuator_motors)),
      servos_pub_(node.publish(topics_.actuator_servos)),
      vehicle_command_pub_(node.publish(topics_.vehicle_command)),
      visual_odometry_pub_(node.publish(topics_.vehicle_visual_odometry)),
      imu_pub_(node.publish(bus::topics::imu)),
      feedback_pub_(node.publish(bus::topics::actuator_feedback)),
      status_pub_(node.publish(bus::topics::hal_status)),
      ack_pub_(node.publish(bus::topics::command_ack)) {
  node.subscribe(topics_.sensor_combined,
                 [this](const px4::SensorCombined_& s) { on_sensor_combined(s); });
  node.subscribe(topics_.vehicle_status,
                 [this](const px4::VehicleStatus_& s) { on_vehicle_status(s); });
  node.subscribe(topics_.vehicle_command_ack, [this](const px4::VehicleCommandAck_& a) {
    OffboardLink::Outbox out;
    const std::uint64_t now = runtime::monotonic_ns();
    link_.on_ack(a, now, out);
    flush(out, now);
  });
  node.subscribe(topics_.timesync_status, [this](const px4::TimesyncStatus_& t) {
    if (const auto bad = check_timesync(t)) return reject_input(*bad);
    clock_.on_timesync(t, realtime_minus_monotonic_ns());
  });
  node.subscribe(topics_.battery_status, [this](const px4::BatteryStatus_& b) {
    if (!b.connected) return;
    if (!std::isfinite(b.voltage_v) || b.voltage_v < 0.f || b.voltage_v > 100.f) {
      return reject_input("battery_status voltage_v " + std::to_string(b.voltage_v));
    }
    battery_v_ = b.voltage_v;
    battery_remaining_ =
        std::isfinite(b.remaining) && b.remaining >= 0.f && b.remaining <= 1.f ? b.remaining : -1.0;
    battery_scale_ = ActuatorMapping::usable_battery_scale(b.scale);
  });
  node.subscribe(topics_.vehicle_odometry,
                 [this](const px4::VehicleOdometry_& o) { plausibility_.on_vehicle_odometry(o); });
  node.subscribe(bus::topics::actuator_command,
                 [this](const msg::ActuatorCommand& c) { on_actuator_command(c); });
  node.subscribe(bus::topics::command, [this](const msg::Command& c) { on_command(c); });
  if (options_.forward_mocap) {
    node.subscribe(bus::topics::mocap_pose, [this](const msg::MocapPose& p) { on_mocap(p); });
  }
  // Faster than the heartbeat so its period holds to a few ms.
  node.executor().add_timer(std::chrono::milliseconds(5), [this] { on_tick(); });
  publish_status(runtime::monotonic_ns());
}

void HalPx4Service::flush(OffboardLink::Outbox& out, std::uint64_t now_ns) {
  for (auto& vc : out.commands) {
    vc.timestamp = clock_.valid() ? clock_.to_px4_us(now_ns) : 0;
    vehicle_command_pub_.write(vc);
  }
  for (const auto& ack : out.acks) ack_pub_.write(ack);
  for (const auto& e : out.events) spdlog::info("{}", e);
  if (!out.events.empty() || !out.acks.empty()) publish_status(now_ns);
}

void HalPx4Service::on_tick() {
  const std::uint64_t now = runtime::monotonic_ns();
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
  // Not flying: stopped motors at the heartbeat rate, so PX4's outputs see
  // NaN (stopped) rather than nothing. Flying: setpoints go out per command.
  if (link_.setpoints_allowed() && !link_.flying_allowed() &&
      now >= last_setpoint_ns_ + options_.link.heartbeat_period_ns) {
    px4::ActuatorMotors_ motors{};
    px4::ActuatorServos_ servos{};
    mapping_.map_stopped(motors, servos);
    publish_setpoints(motors, servos, now);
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
  plausibility_.on_sensor_combined(s);
  if (plausibility_.verdict() == Px4Plausibility::Verdict::kImplausible) return;
  if (plausibility_.verdict() == Px4Plausibility::Verdict::kPlausible) link_.plausible();
  if (const auto bad = check_sensor_combined(s, last_sensor_us_)) return reject_input(*bad);
  last_sensor_us_ = s.timestamp;
  clock_.on_arrival(s.timestamp, now);
  msg::Imu imu{};
  imu.hdr.stamp_ns = clock_.to_graph_ns(s.timestamp);
  imu.hdr.origin_ns = imu.hdr.stamp_ns;
  imu.hdr.seq = ++imu_seq_;
  imu.hdr.clock_id = options_.clock_id;
  for (int i = 0; i < 3; ++i) {
    imu.gyro_frd_rad_s[i] = s.gyro_rad[i];
    imu.accel_frd_m_s2[i] = s.accelerometer_m_s2[i];
  }
  recent_[recent_next_] = {imu.hdr.stamp_ns, s.timestamp};
  recent_next_ = (recent_next_ + 1) % recent_.size();
  imu_pub_.write(imu);
}

void HalPx4Service::on_vehicle_status(const px4::VehicleStatus_& s) {
  const std::uint64_t now = runtime::monotonic_ns();
  plausibility_.on_vehicle_status(s);
  if (plausibility_.verdict() == Px4Plausibility::Verdict::kPlausible) link_.plausible();
  if (const auto bad = check_vehicle_status(s)) return reject_input(*bad);
  OffboardLink::Outbox out;
  const auto before = link_.phase();
  link_.on_vehicle_status(s, now, out);
  if (link_.phase() != before && link_.phase() != OffboardLink::Phase::kActive) gate_.reset();
  flush(out, now);
}

void HalPx4Service::reject_input(const std::string& why) {
  health_.count_rejected();
  input_log_.warn("PX4 sample rejected: {}", why);
}

std::uint64_t HalPx4Service::px4_sample_for(std::uint64_t origin_ns) const {
  for (const auto& p : recent_) {
    if (p.graph_ns == origin_ns && p.px4_us != 0) return p.px4_us;
  }
  return clock_.to_px4_us(origin_ns);
}

void HalPx4Service::on_actuator_command(const msg::ActuatorCommand& cmd) {
  const std::uint64_t now = runtime::monotonic_ns();
  health_.count_loop();
  const auto verdict = gate_.offer(cmd, options_.clock_id);
  if (verdict != hal_sim::ActuatorCommandGate::Verdict::kAccepted) {
    ++rejected_commands_;
    health_.count_rejected();
    reject_log_.warn("actuator_command rejected ({}): {}", hal_sim::to_string(verdict),
                     gate_.last_reason());
    return;
  }
  link_.on_actuator_command(now);
  if (!link_.flying_allowed()) return;
  px4::ActuatorMotors_ motors{};
  px4::ActuatorServos_ servos{};
  mapping_.map(gate_.in_force(), true, battery_scale_, motors, servos);
  motors.timestamp_sample = px4_sample_for(cmd.hdr.origin_ns);
  publish_setpoints(motors, servos, now);
  if (now > cmd.hdr.origin_ns) health_.record_latency_ns(now - cmd.hdr.origin_ns);

  // No ESC telemetry on this path: the feedback is what was sent, mapped back.
  msg::ActuatorFeedback fb{};
  fb.hdr = msg::answering(cmd.hdr, ++feedback_seq_);
  fb.rotor_count = static_cast<std::uint8_t>(mapping_.rotor_count());
  for (std::size_t i = 0; i < mapping_.rotor_count(); ++i) {
    fb.thrust_n[i] = mapping_.thrust_from_motor_control(i, motors.control[mapping_.motor_output(i)],
                                                        battery_scale_);
    fb.tilt_rad[i] = mapping_.tilt_from_servo_control(i, servos.control[mapping_.servo_output(i)]);
  }
  fb.measured = false;
  feedback_pub_.write(fb);
}

void HalPx4Service::on_command(const msg::Command& cmd) {
  const std::uint64_t now = runtime::monotonic_ns();
  OffboardLink::Outbox out;
  std::string reason;
  const auto judge = [&](const msg::Command& c, const char*& r) {
    const std::uint8_t result = link_.on_command(c, now, reason, out);
    r = reason.c_str();
    return result;
  };
  if (auto ack = runtime::answer_command(cmd, "hal-px4", judge)) ack_pub_.write(*ack);
  if (!link_.flying_allowed()) gate_.reset();
  flush(out, now);
}

void HalPx4Service::on_mocap(const msg::MocapPose& pose) {
  if (!clock_.valid() || !pose.tracking_valid) return;
  for (double v : pose.position_ned_m) {
    if (!std::isfinite(v)) return;
  }
  double n2 = 0.0;
  for (double v : pose.attitude_wxyz) n2 += v * v;
  if (!std::isfinite(n2) || std::abs(std::sqrt(n2) - 1.0) > 1e-3) return;
  px4::VehicleOdometry_ o{};
  const std::uint64_t now = runtime::monotonic_ns();
  o.timestamp = clock_.to_px4_us(now);
  o.timestamp_sample = clock_.to_px4_us(pose.hdr.stamp_ns);
  o.pose_frame = px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_NED;
  for (int i = 0; i < 3; ++i) o.position[i] = static_cast<float>(pose.position_ned_m[i]);
  for (int i = 0; i < 4; ++i) o.q[i] = static_cast<float>(pose.attitude_wxyz[i]);  // PX4: w first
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
  s.ready = link_.phase() != OffboardLink::Phase::kConnecting &&
            link_.phase() != OffboardLink::Phase::kRefused && link_.link_ok(now_ns);
  s.armed = link_.px4_armed();
  s.link_ok = link_.link_ok(now_ns);
  s.lockstep = false;
  s.on_ground = !link_.px4_armed();
  s.failsafe = link_.hal_failsafe();
  if (s.failsafe == msg::FAILSAFE_NONE && link_.phase() == OffboardLink::Phase::kActive &&
      !s.link_ok) {
    s.failsafe = msg::FAILSAFE_LINK_LOST;
  }
  s.battery_v = battery_v_;
  s.battery_remaining = battery_remaining_;
  s.rejected_commands = rejected_commands_;
  s.rotor_count = static_cast<std::uint8_t>(mapping_.rotor_count());
  return s;
}

void HalPx4Service::publish_status(std::uint64_t now_ns) {
  msg::HalStatus s = status(now_ns);
  s.hdr.seq = ++status_seq_;
  status_pub_.write(s);
  last_status_pub_ns_ = now_ns;
  const bool degraded = s.failsafe != msg::FAILSAFE_NONE || !s.link_ok;
  health_.set_state(link_.phase() == OffboardLink::Phase::kRefused
                        ? msg::SERVICE_ERROR
                        : (degraded ? msg::SERVICE_DEGRADED : msg::SERVICE_OK),
                    std::string("px4 ") + to_string(link_.phase()));
  if (link_.phase() == OffboardLink::Phase::kRefused) health_.set_error(link_.refusal());
}

}  // namespace omni::hal_px4
