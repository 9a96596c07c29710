// omni-px4-emulator: plays PX4 1.16's side of the uXRCE-DDS bridge for tests
// (not shipped). It publishes what PX4's client publishes and follows the
// rules of PX4 that omni-hal-px4 depends on, with PX4's QoS and topic names.
//
// Behaviour, from PX4's documentation and code (release/1.16):
//  * Offboard is available only after OffboardControlMode has streamed for
//    more than 1 s: docs.px4.io "Offboard Mode" ("The vehicle must be already
//    be receiving a stream of MAVLink setpoint messages or ROS 2
//    OffboardControlMode messages before arming in offboard mode or switching
//    to offboard mode"; px4_ros_com's offboard example streams for 1 s first),
//    and src/modules/commander/ModeUtil/control_mode / offboard checks.
//    A mode switch before that is answered TEMPORARILY_REJECTED.
//  * Arming outside offboard is DENIED when --arm-only-in-offboard (the
//    companion then has no RC-free way to arm; COM_RC_IN_MODE without RC).
//  * Loss of OffboardControlMode for COM_OF_LOSS_T (default 1 s) while in
//    offboard triggers the COM_OBL_RC_ACT fallback (here: Land or Hold), with
//    failsafe set (commander failsafe framework, "offboard_control_signal_lost").
//  * VEHICLE_CMD_NAV_LAND switches to AUTO_LAND; after --land-time-s the land
//    detector disarms (COM_DISARM_LAND).
//  * Every VehicleCommand addressed to it is acked with VehicleCommandAck
//    (commander's answer_command), target = the command's source.
//  * SensorCombined at IMU_INTEG_RATE (200 Hz default). Its stamps, and every
//    other one sent, are what PX4's uXRCE-DDS client puts on the wire: with
//    time sync (UXRCE_DDS_SYNCT = 1, the default) its serialisation adds the
//    sync's (agent - PX4), so they are the companion's CLOCK_REALTIME in us,
//    and TimesyncStatus says estimated_offset = PX4 - agent; with
//    --no-timesync, PX4's boot-time microseconds and no TimesyncStatus.
//    BatteryStatus with a compensation scale.
//  * SIGUSR1 plays the pilot switching to Position mode on the RC; SIGUSR2, in real time, an
//    IMU lost (SensorCombined stops, the rest flows on) or, sent again, found.
//  * --garble plays an older PX4 whose layout differs: the fields arrive
//    shifted, so timestamps and enums are nonsense (the HAL must refuse).
//  * The vehicle is lib/model's SimulatorCore, stepped on the steady clock:
//    PX4 turns each ActuatorMotors fraction into an ESC signal with
//    THR_MDL_FAC (FunctionMotors::updateValues), the motor answers with the
//    vehicle file's curve, and the battery sags by the scale it reports, so
//    the HAL's compensation is what brings the commanded thrust back. Servo
//    controls map to tilts through the vehicle file. SensorCombined carries
//    the body's gyro and specific force. Outside offboard, armed, PX4's own
//    controller is stood in for by a level, slightly sub-hover thrust.
//  * --lockstep (needs --qos-profile lockstep) runs it the way PX4's own
//    lockstep simulation does (docs.px4.io/main/en/simulation/ "Lockstep
//    Simulation": the simulator and PX4 wait on each other, sensor data out,
//    actuator controls back, so sim time replaces the wall clock), with the
//    companion in PX4's place: SensorCombined k goes out, and the physics
//    advances one IMU_INTEG_RATE period only once the ActuatorMotors and
//    ActuatorServos whose timestamp_sample equals that SensorCombined's
//    timestamp have come (ActuatorMotors.msg: "timestamp_sample: the timestamp
//    the data this control response is based on was sampled"). A step that is
//    not answered within --step-timeout-ms of wall time is counted missed and
//    flown on the last controls. Every PX4 time rule (the >1 s heartbeat
//    before offboard, COM_OF_LOSS_T, the land detector, vehicle_status at
//    10 Hz) then runs in sim time, and PX4's clock is sim time from 1 s (no
//    stamp is ever 0). Nobody is waited for while no OffboardControlMode
//    streams, or while PX4 flies by itself (armed outside offboard): those
//    steps go at the wall clock's pace, as a PX4 without a companion would.
//  * In lockstep it also plays the room around PX4: hal-sim's sensor models
//    (services/hal/sim sensors, the same --scenario and --seed) give the IMU
//    noise of SensorCombined and an emulated OptiTrack, published as the
//    graph's mocap_pose, with ground_truth and clock as hal-sim publishes them,
//    so the estimator and omni-fly see what they see with hal-sim. The mocap
//    carries the clock_id of omni-hal-px4's hal_status (the estimator refuses
//    a pose on any other), and is published before the SensorCombined of the step it
//    is due in, so omni-hal-px4 names it in that imu's mocap_seq.
// In real time (the default) the time rules run on the steady clock and the
// IMU is noiseless, without mocap.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <optional>

#include "omni/bus/topics.hpp"
#include "omni/hal_px4/actuator_mapping.hpp"
#include "omni/hal_px4/px4_topics.hpp"
#include "omni/hal_sim/disturbance_field.hpp"
#include "omni/hal_sim/scenario.hpp"
#include "omni/hal_sim/sensors/imu_model.hpp"
#include "omni/hal_sim/sensors/mocap_model.hpp"
#include "omni/model/physical_constants.hpp"
#include "omni/model/simulator_core.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "omni/runtime/service_main.hpp"

namespace {

using namespace omni;
namespace px4 = px4_msgs::msg::dds_;
namespace Cmd = px4_msgs::msg::VehicleCommand_Constants;
namespace AckC = px4_msgs::msg::VehicleCommandAck_Constants;
namespace Status = px4_msgs::msg::VehicleStatus_Constants;
using SteadyClock = std::chrono::steady_clock;

std::atomic<bool> g_takeover{false};
extern "C" void on_usr1(int) {
  g_takeover = true;
}
std::atomic<bool> g_imu_lost{false};
extern "C" void on_usr2(int) {
  g_imu_lost = !g_imu_lost;
}

std::int64_t realtime_minus_monotonic_ns() {
  timespec rt{};
  timespec mono{};
  clock_gettime(CLOCK_REALTIME, &rt);
  clock_gettime(CLOCK_MONOTONIC, &mono);
  return (static_cast<std::int64_t>(rt.tv_sec) - mono.tv_sec) * 1'000'000'000LL +
         (static_cast<std::int64_t>(rt.tv_nsec) - mono.tv_nsec);
}

void put3(std::array<double, 3>& out, const Eigen::Vector3d& v) {
  out = {v.x(), v.y(), v.z()};
}
void put_q(std::array<double, 4>& out, const Eigen::Quaterniond& q) {
  out = {q.w(), q.x(), q.y(), q.z()};
}

struct Options {
  std::string ns;
  double imu_rate_hz = 200.0;
  double com_of_loss_t_s = 1.0;
  std::string obl_action = "land";
  bool arm_only_in_offboard = true;
  double land_time_s = 1.0;
  double battery_for_s = -1.0;  // then battery_status stops (a monitor gone); < 0: never
  double booted_s = 5.0;        // real time: how long ago PX4 booted (its clock's reading)
  bool garble = false;
  bool unanswered_actuator_test = false;
  bool synct = true;  // UXRCE_DDS_SYNCT
  bool lockstep = false;
  double step_timeout_ms = 200.0;
  hal_sim::Scenario scenario;
  std::uint64_t seed = 1;
};

// Sim time 0 is PX4 time 1 s in lockstep, as hal-sim's epoch.
constexpr std::uint64_t kLockstepEpochNs = 1'000'000'000ULL;

class Emulator {
 public:
  Emulator(bus::Node& node, Options o, const model::VehicleSpec& vehicle)
      : o_(std::move(o)),
        vehicle_(vehicle),
        mapping_(vehicle),
        core_(vehicle, o_.scenario.physics),
        disturbance_(o_.scenario, o_.seed),
        imu_model_([&] {
          hal_sim::ImuConfig c = o_.scenario.imu;
          c.rate_hz = o_.imu_rate_hz;
          c.seed = o_.seed;
          return c;
        }()),
        mocap_model_([&] {
          hal_sim::MocapConfig c = o_.scenario.mocap;
          c.seed = o_.seed;
          return c;
        }()),
        command_(core_.make_command()),
        last_step_ns_(runtime::monotonic_ns()),
        topics_(o_.ns),
        // Lockstep: PX4's clock is the sim clock.
        boot_ns_(o_.lockstep ? 0
                             : runtime::monotonic_ns() -
                                   static_cast<std::uint64_t>(std::llround(o_.booted_s * 1e9))),
        sensor_pub_(node.publish(topics_.sensor_combined)),
        status_pub_(node.publish(topics_.vehicle_status)),
        ack_pub_(node.publish(topics_.vehicle_command_ack)),
        timesync_pub_(node.publish(topics_.timesync_status)),
        battery_pub_(node.publish(topics_.battery_status)) {
    steps_per_imu_ =
        std::max(1, static_cast<int>(std::lround(1.0 / (o_.imu_rate_hz * core_.dt_s()))));
    if (o_.lockstep) {
      const hal_sim::InitialState& init = o_.scenario.initial;
      model::RigidBodyState s;
      s.position_ned_m = init.position_ned_m;
      s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(init.yaw_rad, Eigen::Vector3d::UnitZ()));
      core_.reset(s);
      imu_model_.sample(truth_sample(), last_imu_);
      mocap_model_.sample(truth_sample());
      mocap_pub_.emplace(node.publish(bus::topics::mocap_pose));
      truth_pub_.emplace(node.publish(bus::topics::ground_truth));
      clock_pub_.emplace(node.publish(bus::topics::clock));
      // The graph's clock_id is omni-hal-px4's: learn it from its status.
      node.subscribe(bus::topics::hal_status, [this](const msg::HalStatus& h) {
        if (h.hal_kind == msg::HAL_PX4 && h.hdr.clock_id != 0) graph_clock_id_ = h.hdr.clock_id;
      });
    }
    node.subscribe(topics_.offboard_control_mode, [this](const px4::OffboardControlMode_& m) {
      const std::uint64_t now = now_ns();
      if (!m.direct_actuator) return;
      // PX4 takes the heartbeat's stamp off the wire (minus the sync's offset; 0 is "now") and
      // counts it lost once COM_OF_LOSS_T old: a stamp in the wrong clock is no heartbeat.
      if (!o_.lockstep && m.timestamp != 0 && heartbeat_age_ns(m.timestamp) > loss_ns()) {
        ++stale_heartbeats_;
        if (stale_heartbeats_ == 1 || stale_heartbeats_ % 100 == 0)
          spdlog::error("offboard_control_mode stamped {} us: {} stale", m.timestamp,
                        stale_heartbeats_);
        return;
      }
      // A gap longer than the loss timeout restarts the "streaming for 1 s" clock.
      if (heartbeat_since_ == 0 || now > last_heartbeat_ + loss_ns()) heartbeat_since_ = now;
      last_heartbeat_ = now;
    });
    node.subscribe(topics_.actuator_motors, [this](const px4::ActuatorMotors_& m) {
      ++motors_received_;
      // PX4's lockstep pairing: a setpoint names the SensorCombined it answers.
      if (std::isfinite(m.control[0])) {
        bool found = false;
        for (std::uint64_t t : sent_stamps_) found = found || (t == m.timestamp_sample);
        ++(found ? paired_ : unpaired_);
      }
      if (std::isfinite(m.control[0]) && !armed_) {
        ++finite_while_disarmed_;
        spdlog::error("finite motor value {} while disarmed", m.control[0]);
      }
      if (!o_.lockstep) {
        motors_ = m;
        return;
      }
      // Only the answer to the awaited step moves the physics; anything else (the periodic
      // stopped setpoint, a late answer) would make the flight depend on arrival order.
      if (awaiting_ && m.timestamp_sample == awaited_us_) {
        next_motors_ = m;
        got_motors_ = true;
        try_advance();
      }
    });
    node.subscribe(topics_.actuator_servos, [this](const px4::ActuatorServos_& m) {
      if (!o_.lockstep) {
        servos_ = m;
        return;
      }
      if (awaiting_ && m.timestamp_sample == awaited_us_) {
        next_servos_ = m;
        got_servos_ = true;
        try_advance();
      }
    });
    motors_.control.fill(std::nanf(""));
    servos_.control.fill(0.f);
    node.subscribe(topics_.vehicle_command,
                   [this](const px4::VehicleCommand_& c) { on_command(c); });
    if (o_.lockstep) {
      node.executor().add_timer(std::chrono::milliseconds(1), [this] { lockstep_tick(); });
      publish_status();
      send_step();
      return;
    }
    node.executor().add_timer(std::chrono::milliseconds(2), [this] { step_physics(); });
    node.executor().add_timer(
        std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o_.imu_rate_hz)),
        [this] { publish_sensor(); });
    node.executor().add_timer(std::chrono::milliseconds(100), [this] { on_slow_tick(); });
    publish_status();
  }

 private:
  // PX4's time: the steady clock in real time, sim time in lockstep.
  std::uint64_t now_ns() const {
    return o_.lockstep ? kLockstepEpochNs + static_cast<std::uint64_t>(core_.step_count()) *
                                                static_cast<std::uint64_t>(core_.dt_s() * 1e9 + 0.5)
                       : runtime::monotonic_ns();
  }
  std::uint64_t loss_ns() const { return static_cast<std::uint64_t>(o_.com_of_loss_t_s * 1e9); }
  std::uint64_t px4_us(std::uint64_t ns) const { return (ns - boot_ns_) / 1000; }
  // What the uXRCE-DDS client puts on the wire for a stamp taken at `ns`: with time sync on, its
  // serialisation adds (agent - PX4), so the stamp is the agent's CLOCK_REALTIME in us; off, or
  // in lockstep (no agent clock in play), PX4's own.
  bool time_synced() const { return o_.synct && !o_.lockstep; }
  // How old a stamp received from the wire is, in PX4's time, as its deserialisation reads it.
  std::uint64_t heartbeat_age_ns(std::uint64_t wire_stamp_us) const {
    const std::int64_t px4_stamp_us =
        static_cast<std::int64_t>(wire_stamp_us) - (time_synced() ? agent_minus_px4_us() : 0);
    const std::int64_t now_us = static_cast<std::int64_t>(px4_us(now_ns()));
    return px4_stamp_us >= now_us ? 0 : static_cast<std::uint64_t>(now_us - px4_stamp_us) * 1000;
  }
  std::int64_t agent_minus_px4_us() const {
    return (realtime_minus_monotonic_ns() + static_cast<std::int64_t>(boot_ns_)) / 1000;
  }
  std::uint64_t wire_us(std::uint64_t ns) const {
    return time_synced() ? static_cast<std::uint64_t>(static_cast<std::int64_t>(px4_us(ns)) +
                                                      agent_minus_px4_us())
                         : px4_us(ns);
  }
  bool heartbeat_fresh(std::uint64_t now) const {
    return heartbeat_since_ != 0 && now <= last_heartbeat_ + loss_ns();
  }

  void set_nav(std::uint8_t nav, const char* why) {
    if (nav == nav_state_) return;
    spdlog::info("nav_state {} -> {} ({})", nav_state_, nav, why);
    nav_state_ = nav;
    publish_status();
  }

  void ack(const px4::VehicleCommand_& c, std::uint8_t result) {
    px4::VehicleCommandAck_ a{};
    a.timestamp = wire_us(now_ns());
    a.command = c.command;
    a.result = result;
    a.target_system = c.source_system;
    a.target_component = c.source_component;
    ack_pub_.write(a);
    spdlog::info("command {} p1 {} p2 {} -> result {}", c.command, c.param1, c.param2, result);
  }

  void on_command(const px4::VehicleCommand_& c) {
    const std::uint64_t now = now_ns();
    if (c.target_system != 1 && c.target_system != 0) return;
    switch (c.command) {
      case Cmd::VEHICLE_CMD_DO_SET_MODE: {
        const int main_mode = static_cast<int>(c.param2);
        if (main_mode == 6) {
          if (!heartbeat_fresh(now) || now - heartbeat_since_ <= 1'000'000'000ULL) {
            return ack(c, AckC::VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED);
          }
          set_nav(Status::NAVIGATION_STATE_OFFBOARD, "offboard requested");
          failsafe_ = false;
          return ack(c, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
        }
        if (main_mode == 4 && static_cast<int>(c.param3) == 3) {
          set_nav(Status::NAVIGATION_STATE_AUTO_LOITER, "hold requested");
          return ack(c, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
        }
        return ack(c, AckC::VEHICLE_CMD_RESULT_UNSUPPORTED);
      }
      case Cmd::VEHICLE_CMD_COMPONENT_ARM_DISARM:
        if (c.param1 > 0.5f) {
          if (o_.arm_only_in_offboard && nav_state_ != Status::NAVIGATION_STATE_OFFBOARD) {
            return ack(c, AckC::VEHICLE_CMD_RESULT_DENIED);
          }
          armed_ = true;
        } else {
          armed_ = false;
        }
        publish_status();
        return ack(c, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
      case Cmd::VEHICLE_CMD_NAV_LAND:
        land_since_ = now;
        set_nav(Status::NAVIGATION_STATE_AUTO_LAND, "land requested");
        return ack(c, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
      case Cmd::VEHICLE_CMD_ACTUATOR_TEST:
        return on_actuator_test(c);
      default:
        return ack(c, AckC::VEHICLE_CMD_RESULT_UNSUPPORTED);
    }
  }

  // PX4's actuator test (MAV_CMD_ACTUATOR_TEST, 310; Commander::handleCommandActuatorTest and
  // src/lib/mixer_module "actuator_test"): param1 the value (-1..1, NaN = off), param2 the
  // timeout in s (PX4 caps it at 3), param5 the output function as MAVLink's
  // ACTUATOR_OUTPUT_FUNCTION (Motor1 = 1, Servo1 = 33) or, from 1000 on, PX4's own number plus
  // 1000 (Motor1 = 1101, Servo1 = 1201); anything else is UNSUPPORTED. Refused while armed, as
  // commander does.
  void on_actuator_test(const px4::VehicleCommand_& c) {
    if (armed_) return ack(c, AckC::VEHICLE_CMD_RESULT_DENIED);
    int function = static_cast<int>(c.param5 + 0.5f);
    if (function < 1000) {
      if (function >= 1 && function < 1 + 12) {
        function = function - 1 + 101;
      } else if (function >= 33 && function < 33 + 8) {
        function = function - 33 + 201;
      } else {
        return ack(c, AckC::VEHICLE_CMD_RESULT_UNSUPPORTED);
      }
    } else {
      function -= 1000;
    }
    const bool motor = function >= 101 && function <= 112;
    const bool servo = function >= 201 && function <= 208;
    if (!motor && !servo) return ack(c, AckC::VEHICLE_CMD_RESULT_DENIED);
    const int output = function - (motor ? 100 : 200);
    // A timeout of 0 or less is ACTION_RELEASE_CONTROL, whatever the value.
    if (!(c.param2 > 0.f)) {
      spdlog::info("actuator test: {} {} released", motor ? "motor" : "servo", output);
      return ack(c, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
    }
    if (!(std::isnan(c.param1) || std::abs(c.param1) <= 1.f) || !(c.param2 <= 10.f)) {
      return ack(c, AckC::VEHICLE_CMD_RESULT_DENIED);
    }
    spdlog::info("actuator test: {} {} = {} for {} s", motor ? "motor" : "servo", output, c.param1,
                 c.param2);
    ++actuator_tests_;
    if (o_.unanswered_actuator_test) return;
    return ack(c, AckC::VEHICLE_CMD_RESULT_ACCEPTED);
  }

  // What the motors and servos do for the next physics steps.
  void apply_controls() {
    const bool offboard = nav_state_ == Status::NAVIGATION_STATE_OFFBOARD;
    const double f = vehicle_.thrust_curve_factor;
    command_.armed = armed_;
    for (std::size_t i = 0; i < vehicle_.rotors.size(); ++i) {
      const auto& r = vehicle_.rotors[i];
      double thrust = 0.0;
      double tilt = 0.0;
      if (armed_ && offboard) {
        const float c = motors_.control[r.motor_output];
        if (std::isfinite(c)) {
          const double signal = hal_px4::px4_motor_signal(c, f);
          thrust = r.thrust_max_n * hal_px4::thrust_fraction_from_signal(signal, f) / kBatteryScale;
        }
        tilt = mapping_.tilt_from_servo_control(i, servos_.control[r.servo_output]);
      } else if (armed_) {
        thrust = 0.97 * vehicle_.hover_thrust_n();
      }
      command_.thrust_n[static_cast<Eigen::Index>(i)] = thrust;
      command_.tilt_rad[static_cast<Eigen::Index>(i)] = tilt;
    }
  }

  void step_physics() {
    const std::uint64_t now = runtime::monotonic_ns();
    const double dt = core_.dt_s();
    int steps = static_cast<int>(static_cast<double>(now - last_step_ns_) * 1e-9 / dt);
    if (steps <= 0) return;
    last_step_ns_ += static_cast<std::uint64_t>(steps * dt * 1e9);
    steps = std::min(steps, 50);  // a stalled process does not replay seconds at once
    apply_controls();
    for (int k = 0; k < steps; ++k) core_.step(command_);
  }

  hal_sim::TruthSample truth_sample() const {
    const auto& x = core_.state();
    hal_sim::TruthSample t;
    t.t_s = core_.time_s();
    t.position_ned_m = x.position_ned_m;
    t.velocity_ned_m_s = x.velocity_ned_m_s;
    t.acceleration_ned_m_s2 = core_.acceleration_ned_m_s2();
    t.attitude = x.attitude;
    t.angular_velocity_frd_rad_s = x.angular_velocity_frd_rad_s;
    return t;
  }

  // --- lockstep -------------------------------------------------------------------------

  // The companion is in the loop: it streams the heartbeat and PX4 is not flying by itself.
  bool answer_expected() const {
    const bool flying_itself = armed_ && nav_state_ != Status::NAVIGATION_STATE_OFFBOARD;
    // A companion that stopped answering (it died, or is being swapped) is not waited for on
    // every step until COM_OF_LOSS_T of sim time has passed at 200 ms a step.
    return heartbeat_fresh(now_ns()) && !flying_itself && consecutive_missed_ < kMaxMissedInARow;
  }

  // Sensors at the current sim time: the mocap due by now, then SensorCombined k, then wait.
  void send_step() {
    const hal_sim::TruthSample truth = truth_sample();
    hal_sim::MocapFrame frame;
    while (mocap_model_.pop_ready(truth.t_s, frame)) {
      if (graph_clock_id_ == 0) continue;  // no graph to stamp it for yet
      msg::MocapPose m{};
      const std::uint64_t stamp =
          kLockstepEpochNs + static_cast<std::uint64_t>(std::llround(frame.stamp_s * 1e9));
      m.hdr = {stamp, stamp, ++mocap_published_, graph_clock_id_};
      put3(m.position_ned_m, frame.position_ned_m);
      put_q(m.attitude_wxyz, frame.attitude);
      m.tracking_valid = frame.tracking_valid;
      m.mean_error_m = frame.mean_error_m;
      m.rigid_body_id = 1;
      m.source = msg::MOCAP_SOURCE_SIM;
      mocap_pub_->write(m);
    }
    const std::uint64_t now = now_ns();
    px4::SensorCombined_ s{};
    s.timestamp = px4_us(now);
    for (int i = 0; i < 3; ++i) {
      s.gyro_rad[i] = static_cast<float>(last_imu_.gyro_frd_rad_s[i]);
      s.accelerometer_m_s2[i] = static_cast<float>(last_imu_.accel_frd_m_s2[i]);
    }
    s.gyro_integral_dt = static_cast<std::uint32_t>(1e6 / o_.imu_rate_hz);
    s.accelerometer_integral_dt = s.gyro_integral_dt;
    sent_stamps_[sent_next_] = s.timestamp;
    sent_next_ = (sent_next_ + 1) % sent_stamps_.size();
    awaited_us_ = s.timestamp;
    awaiting_ = true;
    got_motors_ = got_servos_ = false;
    step_sent_at_ = SteadyClock::now();
    sensor_pub_.write(s);

    msg::GroundTruth g{};
    g.hdr = {now, now, ++truth_seq_, graph_clock_id_};
    put3(g.position_ned_m, truth.position_ned_m);
    put3(g.velocity_ned_m_s, truth.velocity_ned_m_s);
    put3(g.acceleration_ned_m_s2, truth.acceleration_ned_m_s2);
    put_q(g.attitude_wxyz, truth.attitude);
    put3(g.angular_velocity_frd_rad_s, truth.angular_velocity_frd_rad_s);
    g.on_ground = core_.ground().on_ground;
    truth_pub_->write(g);
    msg::SimClock c{};
    c.hdr = g.hdr;
    c.sim_time_ns = now - kLockstepEpochNs;
    c.step = static_cast<std::uint64_t>(core_.step_count());
    clock_pub_->write(c);
  }

  void try_advance() {
    if (!got_motors_ || !got_servos_) return;
    motors_ = next_motors_;
    servos_ = next_servos_;
    ++answered_steps_;
    consecutive_missed_ = 0;
    advance();
  }

  // One IMU period of physics with the controls in force, then the next step's sensors.
  void advance() {
    awaiting_ = false;
    apply_controls();
    const double dt = core_.dt_s();
    // PX4's land detector with COM_DISARM_LAND (2 s default, commander): armed on the ground
    // with the motors stopped disarms, as hal-sim does when the graph lands.
    bool stopped = true;
    for (const auto& r : vehicle_.rotors)
      stopped = stopped && !std::isfinite(motors_.control[r.motor_output]);
    if (armed_ && nav_state_ == Status::NAVIGATION_STATE_OFFBOARD && stopped &&
        core_.ground().on_ground) {
      idle_on_ground_s_ += dt * steps_per_imu_;
      if (idle_on_ground_s_ >= kComDisarmLandS) {
        armed_ = false;
        idle_on_ground_s_ = 0.0;
        spdlog::info("landed: disarmed after COM_DISARM_LAND");
        publish_status();
      }
    } else {
      idle_on_ground_s_ = 0.0;
    }
    for (int k = 0; k < steps_per_imu_; ++k) {
      core_.step(command_, disturbance_.step(core_.time_s(), dt));
      const hal_sim::TruthSample truth = truth_sample();
      hal_sim::ImuSample imu;
      if (imu_model_.sample(truth, imu)) last_imu_ = imu;
      mocap_model_.sample(truth);
      // Commander's rules every 100 ms of sim time.
      if (core_.step_count() % static_cast<std::int64_t>(std::lround(0.1 / dt)) == 0) {
        on_slow_tick();
      }
    }
    send_step();
  }

  void lockstep_tick() {
    if (!awaiting_) return;
    const auto waited = SteadyClock::now() - step_sent_at_;
    if (!answer_expected()) {
      // Nobody in the loop: keep the wall clock's pace rather than spin.
      if (waited >= std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o_.imu_rate_hz))) {
        advance();
      }
      return;
    }
    if (waited >= std::chrono::microseconds(static_cast<std::int64_t>(o_.step_timeout_ms * 1e3))) {
      ++missed_steps_;
      ++consecutive_missed_;
      advance();
    }
  }

  // --- real time ------------------------------------------------------------------------

  void publish_sensor() {
    const std::uint64_t now = runtime::monotonic_ns();
    if (g_imu_lost) return;
    px4::SensorCombined_ s{};
    s.timestamp = wire_us(now);
    const auto& x = core_.state();
    const Eigen::Vector3d g(0.0, 0.0, model::kStandardGravity_m_s2);
    const Eigen::Vector3d f_frd = x.attitude.conjugate() * (core_.acceleration_ned_m_s2() - g);
    for (int i = 0; i < 3; ++i) {
      s.gyro_rad[i] = static_cast<float>(x.angular_velocity_frd_rad_s[i]);
      s.accelerometer_m_s2[i] = static_cast<float>(f_frd[i]);
    }
    s.gyro_integral_dt = static_cast<std::uint32_t>(1e6 / o_.imu_rate_hz);
    s.accelerometer_integral_dt = s.gyro_integral_dt;
    s.accelerometer_timestamp_relative = 0;
    if (o_.garble) {
      // Another layout read as this one: the stamp is gone, fields are shifted.
      s.timestamp = 0;
      std::memcpy(&s.gyro_rad[0], "\xff\xff\xff\x7f", 4);
    }
    sent_stamps_[sent_next_] = s.timestamp;
    sent_next_ = (sent_next_ + 1) % sent_stamps_.size();
    sensor_pub_.write(s);
  }

  void publish_status() {
    px4::VehicleStatus_ s{};
    s.timestamp = wire_us(now_ns());
    s.arming_state = armed_ ? Status::ARMING_STATE_ARMED : Status::ARMING_STATE_DISARMED;
    s.nav_state = nav_state_;
    s.nav_state_user_intention = nav_state_;
    s.failsafe = failsafe_;
    s.vehicle_type = Status::VEHICLE_TYPE_ROTARY_WING;
    s.system_id = 1;
    s.component_id = 1;
    s.pre_flight_checks_pass = true;
    if (o_.garble) s.arming_state = 77;
    status_pub_.write(s);
  }

  void on_slow_tick() {
    const std::uint64_t now = now_ns();
    if (g_takeover.exchange(false)) set_nav(Status::NAVIGATION_STATE_POSCTL, "pilot took over");
    if (nav_state_ == Status::NAVIGATION_STATE_OFFBOARD && !heartbeat_fresh(now)) {
      failsafe_ = true;
      if (o_.obl_action == "land") {
        land_since_ = now;
        set_nav(Status::NAVIGATION_STATE_AUTO_LAND, "offboard lost for COM_OF_LOSS_T");
      } else {
        set_nav(Status::NAVIGATION_STATE_AUTO_LOITER, "offboard lost for COM_OF_LOSS_T");
      }
    }
    if (armed_ && nav_state_ == Status::NAVIGATION_STATE_AUTO_LAND &&
        now > land_since_ + static_cast<std::uint64_t>(o_.land_time_s * 1e9)) {
      armed_ = false;
      spdlog::info("landed: disarmed by the land detector");
    }
    // vehicle_status at 10 Hz, as PX4's commander does while something changes.
    publish_status();
    // PX4 publishes TimesyncStatus only while it runs time sync; its offset is PX4 - agent.
    px4::TimesyncStatus_ t{};
    t.timestamp = wire_us(now);
    if (time_synced()) {
      t.source_protocol = px4_msgs::msg::TimesyncStatus_Constants::SOURCE_PROTOCOL_DDS;
      const std::int64_t companion_us =
          (static_cast<std::int64_t>(runtime::monotonic_ns()) + realtime_minus_monotonic_ns()) /
          1000;
      t.remote_timestamp = static_cast<std::uint64_t>(companion_us);
      t.estimated_offset = -agent_minus_px4_us();
      t.observed_offset = t.estimated_offset;
      t.round_trip_time = 200;
      timesync_pub_.write(t);
    }
    if (++slow_ticks_ % 10 == 0 &&
        (o_.battery_for_s < 0.0 || slow_ticks_ <= o_.battery_for_s * 10)) {
      px4::BatteryStatus_ b{};
      b.timestamp = t.timestamp;
      b.connected = true;
      b.voltage_v = 15.6f;
      b.remaining = 0.8f;
      b.scale = static_cast<float>(kBatteryScale);
      b.cell_count = 4;
      battery_pub_.write(b);
      spdlog::info(
          "motors received {}, finite while disarmed {}, paired {} unpaired {}, lockstep answered "
          "{} missed {}, actuator tests {}",
          motors_received_, finite_while_disarmed_, paired_, unpaired_, answered_steps_,
          missed_steps_, actuator_tests_);
    }
  }

  static constexpr double kBatteryScale = 1.05;
  static constexpr double kComDisarmLandS = 2.0;
  static constexpr std::uint32_t kMaxMissedInARow = 5;
  Options o_;
  model::VehicleSpec vehicle_;
  hal_px4::ActuatorMapping mapping_;
  model::SimulatorCore core_;
  hal_sim::DisturbanceField disturbance_;
  hal_sim::ImuModel imu_model_;
  hal_sim::MocapModel mocap_model_;
  model::ActuatorCommand command_;
  std::uint64_t last_step_ns_;
  px4::ActuatorMotors_ motors_{};
  px4::ActuatorServos_ servos_{};
  hal_px4::Px4Topics topics_;
  std::uint64_t boot_ns_;
  std::uint64_t stale_heartbeats_ = 0;
  bus::Publisher<px4::SensorCombined_> sensor_pub_;
  bus::Publisher<px4::VehicleStatus_> status_pub_;
  bus::Publisher<px4::VehicleCommandAck_> ack_pub_;
  bus::Publisher<px4::TimesyncStatus_> timesync_pub_;
  bus::Publisher<px4::BatteryStatus_> battery_pub_;
  std::optional<bus::Publisher<msg::MocapPose>> mocap_pub_;
  std::optional<bus::Publisher<msg::GroundTruth>> truth_pub_;
  std::optional<bus::Publisher<msg::SimClock>> clock_pub_;
  std::uint64_t heartbeat_since_ = 0;
  std::uint64_t last_heartbeat_ = 0;
  std::uint64_t land_since_ = 0;
  bool armed_ = false;
  bool failsafe_ = false;
  std::uint8_t nav_state_ = Status::NAVIGATION_STATE_POSCTL;
  std::uint64_t motors_received_ = 0;
  std::uint64_t finite_while_disarmed_ = 0;
  std::uint64_t slow_ticks_ = 0;
  std::array<std::uint64_t, 256> sent_stamps_{};
  std::size_t sent_next_ = 0;
  std::uint64_t paired_ = 0;
  std::uint64_t unpaired_ = 0;
  std::uint64_t actuator_tests_ = 0;
  // Lockstep.
  int steps_per_imu_ = 1;
  bool awaiting_ = false;
  std::uint64_t awaited_us_ = 0;
  bool got_motors_ = false;
  bool got_servos_ = false;
  px4::ActuatorMotors_ next_motors_{};
  px4::ActuatorServos_ next_servos_{};
  SteadyClock::time_point step_sent_at_{};
  std::uint64_t answered_steps_ = 0;
  std::uint64_t missed_steps_ = 0;
  std::uint32_t consecutive_missed_ = 0;
  std::uint32_t graph_clock_id_ = 0;
  std::uint64_t mocap_published_ = 0;
  std::uint64_t truth_seq_ = 0;
  hal_sim::ImuSample last_imu_{};
  double idle_on_ground_s_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  runtime::ServiceMain svc("px4-emulator", "Test double of PX4 1.16 behind the uXRCE-DDS agent");
  Options o;
  std::string scenario_file;
  const std::string& vehicle_file = svc.add_vehicle_flag();
  svc.app().add_option("--px4-namespace", o.ns, "rt/<ns>/fmu/...");
  svc.app()
      .add_option("--imu-rate-hz", o.imu_rate_hz, "IMU_INTEG_RATE")
      ->check(omni::runtime::finite_range(50.0, 1000.0));
  svc.app()
      .add_option("--com-of-loss-t", o.com_of_loss_t_s, "COM_OF_LOSS_T, s")
      ->check(omni::runtime::finite_range(0.1, 60.0));
  svc.app()
      .add_option("--obl-action", o.obl_action, "COM_OBL_RC_ACT: land or hold")
      ->check(CLI::IsMember({"land", "hold"}));
  svc.app().add_flag("--allow-arm-outside-offboard{false}", o.arm_only_in_offboard,
                     "Accept ARM in any mode");
  svc.app().add_option("--land-time-s", o.land_time_s, "AUTO_LAND until the land detector disarms");
  svc.app().add_flag("--garble", o.garble, "Play a PX4 with another message layout");
  svc.app().add_flag("--unanswered-actuator-test", o.unanswered_actuator_test,
                     "Run an actuator test but lose its ack");
  svc.app().add_flag("--no-timesync{false}", o.synct,
                     "UXRCE_DDS_SYNCT = 0: stamps are PX4's boot time, no TimesyncStatus");
  svc.app()
      .add_option("--booted-s", o.booted_s, "real time: PX4's uptime at start, s")
      ->check(CLI::Range(0.0, 1e6));
  svc.app().add_option("--battery-for-s", o.battery_for_s,
                       "Stop battery_status after this long (a battery monitor lost)");
  auto* mode = svc.app().add_option_group("stepping", "How the emulated vehicle steps");
  mode->add_flag("--lockstep", o.lockstep,
                 "Sim time, paired with the companion's answers (needs --qos-profile lockstep)");
  mode->add_flag("--realtime{false}", o.lockstep, "Step on the steady clock (the default)");
  svc.app()
      .add_option("--step-timeout-ms", o.step_timeout_ms, "Lockstep: wait this long for an answer")
      ->check(omni::runtime::finite_range(1.0, 60000.0));
  svc.app()
      .add_option("--scenario", scenario_file, "hal-sim scenario file (lockstep: sensors, start)")
      ->check(CLI::ExistingFile);
  svc.app().add_option("--seed", o.seed, "Seed of the sensor noise (lockstep)");
  if (auto rc = svc.parse(argc, argv)) return *rc;
  if (o.lockstep && svc.node().options().profile != bus::QosProfile::kLockstep) {
    spdlog::error("--lockstep needs --qos-profile lockstep: a best-effort stream may drop a step");
    return runtime::ServiceMain::kBadConfig;
  }
  std::signal(SIGUSR1, on_usr1);
  std::signal(SIGUSR2, on_usr2);
  const auto vehicle = svc.load([&] { return model::load_vehicle_file(vehicle_file); });
  if (!vehicle) return runtime::ServiceMain::kBadConfig;
  const auto scenario = svc.load([&] {
    return scenario_file.empty() ? hal_sim::Scenario{} : hal_sim::load_scenario_file(scenario_file);
  });
  if (!scenario) return runtime::ServiceMain::kBadConfig;
  o.scenario = *scenario;
  const auto emulator =
      svc.load([&] { return std::make_unique<Emulator>(svc.node(), o, *vehicle); });
  if (!emulator) return runtime::ServiceMain::kBadConfig;
  svc.health().set_state(msg::SERVICE_OK,
                         o.lockstep ? "emulating PX4 1.16, lockstep" : "emulating PX4 1.16");
  return svc.spin();
}
