#include "omni/hal_sim/sim_hal.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace omni::hal_sim {
namespace {

// PX4's MAV_CMD_COMPONENT_ARM_DISARM param2 magic that forces a disarm in the air.
constexpr double kForceDisarm = 21196.0;
// PX4 COM_DISARM_LAND: armed on the ground with the motors commanded off for this long disarms.
constexpr double kAutoDisarmOnGroundS = 2.0;

model::RigidBodyState initial_state(const InitialState& init) {
  model::RigidBodyState s;
  s.position_ned_m = init.position_ned_m;
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(init.yaw_rad, Eigen::Vector3d::UnitZ()));
  return s;
}

template <std::size_t N>
void put(std::array<double, N>& out, const Eigen::Ref<const Eigen::VectorXd>& v) {
  for (Eigen::Index i = 0; i < v.size() && static_cast<std::size_t>(i) < N; ++i) {
    out[static_cast<std::size_t>(i)] = v[i];
  }
}

void put3(std::array<double, 3>& out, const Eigen::Vector3d& v) {
  out = {v.x(), v.y(), v.z()};
}
void put_q(std::array<double, 4>& out, const Eigen::Quaterniond& q) {
  out = {q.w(), q.x(), q.y(), q.z()};
}

}  // namespace

SimHal::SimHal(const model::VehicleSpec& vehicle, const SimHalOptions& options)
    : vehicle_(vehicle),
      options_(options),
      core_(vehicle, options.scenario.physics),
      disturbance_(options.scenario, options.seed),
      imu_([&] {
        ImuConfig c = options.scenario.imu;
        c.seed = options.seed;
        return c;
      }()),
      mocap_([&] {
        MocapConfig c = options.scenario.mocap;
        c.seed = options.seed;
        return c;
      }()),
      gate_(vehicle),
      watchdog_(
          std::chrono::nanoseconds(static_cast<std::int64_t>(options.command_timeout_s * 1e9))),
      lander_(vehicle),
      actuator_test_(vehicle_),
      applied_(core_.make_command()) {
  const model::RigidBodyState init = initial_state(options.scenario.initial);
  if (init.position_ned_m.z() < 0.0) {
    const Eigen::VectorXd hover =
        Eigen::VectorXd::Constant(core_.rotor_count(), vehicle.hover_thrust_n());
    core_.reset(init, hover, Eigen::VectorXd::Zero(core_.rotor_count()));
  } else {
    core_.reset(init);
  }
  const std::uint8_t n = static_cast<std::uint8_t>(core_.rotor_count());
  out_.feedback.rotor_count = n;
  status_.hal_kind = msg::HAL_SIM;
  status_.rotor_count = n;
  status_.lockstep = options.lockstep;
  status_.ready = true;
  status_.link_ok = true;
  // The battery is not modelled: it reads as a full 4S pack, so no battery failsafe fires.
  status_.battery_v = 16.8;
  status_.battery_remaining = 1.0;
}

std::uint64_t SimHal::stamp_of(double t_s) const {
  return options_.epoch_ns + static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

std::uint64_t SimHal::now_ns() const {
  return stamp_of(core_.time_s());
}

void SimHal::fill_truth() {
  const model::RigidBodyState& s = core_.state();
  msg::GroundTruth& t = out_.truth;
  put3(t.position_ned_m, s.position_ned_m);
  put3(t.velocity_ned_m_s, s.velocity_ned_m_s);
  put3(t.acceleration_ned_m_s2, core_.acceleration_ned_m_s2());
  put_q(t.attitude_wxyz, s.attitude);
  put3(t.angular_velocity_frd_rad_s, s.angular_velocity_frd_rad_s);
  t.on_ground = core_.ground().on_ground;
}

const SimHal::Outputs& SimHal::sense() {
  const double t = core_.time_s();
  const std::uint64_t now = stamp_of(t);
  const model::RigidBodyState& s = core_.state();
  TruthSample truth;
  truth.t_s = t;
  truth.position_ned_m = s.position_ned_m;
  truth.velocity_ned_m_s = s.velocity_ned_m_s;
  truth.acceleration_ned_m_s2 = core_.acceleration_ned_m_s2();
  truth.attitude = s.attitude;
  truth.angular_velocity_frd_rad_s = s.angular_velocity_frd_rad_s;

  out_.mocap_count = 0;
  mocap_.sample(truth);
  MocapFrame frame;
  while (out_.mocap_count < out_.mocap.size() && mocap_.pop_ready(t, frame)) {
    msg::MocapPose& m = out_.mocap[out_.mocap_count++];
    const std::uint64_t stamp = stamp_of(frame.stamp_s);
    m.hdr = {stamp, stamp, ++mocap_published_, options_.clock_id};
    put3(m.position_ned_m, frame.position_ned_m);
    put_q(m.attitude_wxyz, frame.attitude);
    m.tracking_valid = frame.tracking_valid;
    m.mean_error_m = frame.mean_error_m;
    m.rigid_body_id = 1;
    m.source = msg::MOCAP_SOURCE_SIM;
  }

  ImuSample sample;
  out_.imu_due = imu_.sample(truth, sample);
  if (out_.imu_due) {
    msg::Imu& imu = out_.imu;
    const std::uint64_t stamp = stamp_of(sample.stamp_s);
    imu.hdr = {stamp, stamp, sample.seq, options_.clock_id};
    put3(imu.gyro_frd_rad_s, sample.gyro_frd_rad_s);
    put3(imu.accel_frd_m_s2, sample.accel_frd_m_s2);
    imu.mocap_seq = mocap_published_;
  }

  ++step_seq_;
  fill_truth();
  out_.truth.hdr = {now, now, step_seq_, options_.clock_id};
  out_.clock.hdr = out_.truth.hdr;
  out_.clock.sim_time_ns = now - options_.epoch_ns;
  out_.clock.step = static_cast<std::uint64_t>(core_.step_count());
  constexpr std::uint64_t kStatusPeriodNs = 100'000'000;
  const std::uint64_t tenth = out_.clock.sim_time_ns / kStatusPeriodNs;
  out_.status_due =
      step_seq_ == 1 ? out_.clock.sim_time_ns % kStatusPeriodNs == 0 : tenth != status_tenth_;
  status_tenth_ = tenth;

  const model::ActuatorState& a = core_.actuators();
  msg::ActuatorFeedback& fb = out_.feedback;
  fb.hdr = out_.truth.hdr;
  put(fb.thrust_n, a.thrust_n);
  put(fb.speed_rad_s, a.speed_rad_s);
  put(fb.tilt_rad, a.tilt_rad);
  put(fb.tilt_rate_rad_s, a.tilt_rate_rad_s);
  fb.measured = false;
  return out_;
}

void SimHal::advance() {
  const double dt = core_.dt_s();
  const bool on_ground = core_.ground().on_ground;
  if (armed_ && !lander_.engaged() && !options_.lockstep && watchdog_.stale(now_ns())) {
    if (on_ground) {
      disarm("actuator commands stopped while on the ground");
    } else {
      engage_fallback("actuator commands stopped in flight");
    }
  }
  if (lander_.engaged()) {
    lander_.command(core_.state(), on_ground, dt, applied_);
    if (lander_.landed()) disarm("fallback landing complete");
  } else if (armed_ && gate_.has_command() && gate_.in_force().armed) {
    const msg::ActuatorCommand& c = gate_.in_force();
    for (int i = 0; i < core_.rotor_count(); ++i) {
      applied_.thrust_n[i] = c.thrust_n[static_cast<std::size_t>(i)];
      applied_.tilt_rad[i] = c.tilt_rad[static_cast<std::size_t>(i)];
    }
    applied_.armed = true;
    idle_on_ground_s_ = 0.0;
  } else if (!armed_ && actuator_test_.active() && !actuator_test_.expire(core_.time_s())) {
    actuator_test_.command(applied_);
  } else {
    if (!actuator_test_.active() && !core_.props_fitted()) {
      core_.set_props_fitted(true);
      last_event_ = "actuator test done";
    }
    applied_.thrust_n.setZero();
    applied_.tilt_rad.setZero();
    applied_.armed = false;
    if (armed_ && on_ground) {
      idle_on_ground_s_ += dt;
      if (idle_on_ground_s_ >= kAutoDisarmOnGroundS) disarm("landed: motors off for 2 s");
    }
  }
  core_.step(applied_, disturbance_.step(core_.time_s(), dt));
}

ActuatorCommandGate::Verdict SimHal::on_actuator_command(const msg::ActuatorCommand& cmd) {
  const auto verdict = gate_.offer(cmd, options_.clock_id, now_ns());
  if (verdict == ActuatorCommandGate::Verdict::kAccepted) watchdog_.on_command(cmd.hdr.origin_ns);
  return verdict;
}

void SimHal::on_answered_step() {
  consecutive_missed_ = 0;
}

void SimHal::on_missed_step() {
  ++missed_steps_;
  on_refused_answer();
}

void SimHal::on_refused_answer() {
  ++consecutive_missed_;
  if (!armed_ || lander_.engaged() || consecutive_missed_ < options_.fallback_after_missed) return;
  if (core_.ground().on_ground) {
    disarm("actuator commands stopped while on the ground");
  } else {
    engage_fallback("actuator commands stopped in flight");
  }
}

std::uint8_t SimHal::on_command(const msg::Command& cmd, std::string& reason) {
  const bool on_ground = core_.ground().on_ground;
  switch (cmd.kind) {
    case msg::CMD_ARM:
      if (actuator_test_.active()) {
        reason = kArmDuringActuatorTest;
        return msg::ACK_REJECTED;
      }
      if (lander_.engaged()) {
        reason = "the fallback landing is in progress";
        return msg::ACK_REJECTED;
      }
      if (armed_) {
        reason = "already armed";
        return msg::ACK_ACCEPTED;
      }
      if (!on_ground) {
        reason = "not on the ground";
        return msg::ACK_REJECTED;
      }
      // In real time an arm before the pipeline answers would be taken back by the watchdog
      // one command timeout later; refused, the sender hears why and can try again. In lockstep
      // time waits for the pipeline, so there is nothing to refuse.
      if (!options_.lockstep && !watchdog_.fresh(now_ns())) {
        reason = "no recent actuator_command: the pipeline is not answering";
        return msg::ACK_REJECTED;
      }
      armed_ = true;
      idle_on_ground_s_ = 0.0;
      gate_.reset();
      // The pipeline must answer from now on, or the watchdog disarms again.
      watchdog_.reset();
      watchdog_.on_command(now_ns());
      consecutive_missed_ = 0;
      last_event_ = "armed";
      reason = "armed";
      return msg::ACK_ACCEPTED;
    case msg::CMD_DISARM:
      if (!armed_) {
        reason = "already disarmed";
        return msg::ACK_ACCEPTED;
      }
      if (!on_ground && cmd.param[0] != kForceDisarm) {
        reason = "airborne: land first, or force with param[0] = 21196";
        return msg::ACK_REJECTED;
      }
      disarm("disarm command");
      reason = "disarmed";
      return msg::ACK_ACCEPTED;
    case msg::CMD_ACTUATOR_TEST: {
      if (armed_) {
        reason = "armed for flight: disarm first";
        return msg::ACK_REJECTED;
      }
      if (!on_ground) {
        reason = "not on the ground";
        return msg::ACK_REJECTED;
      }
      const std::uint8_t result = actuator_test_.start(cmd, core_.time_s(), reason);
      if (result == msg::ACK_ACCEPTED) {
        core_.set_props_fitted(false);
        last_event_ = "actuator test: " + reason;
      }
      return result;
    }
    case msg::CMD_KILL:
      actuator_test_.stop();
      disarm("kill command");
      reason = "motors killed";
      return msg::ACK_ACCEPTED;
    default:
      reason = "not a HAL command";
      return msg::ACK_UNSUPPORTED;
  }
}

void SimHal::disarm(const char* why) {
  armed_ = false;
  lander_.disengage();
  gate_.reset();
  watchdog_.reset();
  applied_.thrust_n.setZero();
  applied_.tilt_rad.setZero();
  applied_.armed = false;
  last_event_ = std::string("disarmed: ") + why;
}

void SimHal::engage_fallback(const char* why) {
  lander_.engage(core_.state());
  last_event_ = std::string("fallback landing: ") + why;
}

const msg::HalStatus& SimHal::status() {
  const std::uint64_t now = now_ns();
  status_.hdr = {now, now, status_.hdr.seq + 1, options_.clock_id};
  status_.armed = armed_;
  status_.on_ground = core_.ground().on_ground;
  status_.failsafe = lander_.engaged() ? msg::FAILSAFE_FALLBACK_LAND : msg::FAILSAFE_NONE;
  status_.missed_steps = missed_steps_;
  status_.rejected_commands = gate_.rejected();
  return status_;
}

}  // namespace omni::hal_sim
