#include "omni/controller/controller.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "omni/controller/attitude_control.hpp"
#include "omni/controller/input_checks.hpp"
#include "omni/msg/command_check.hpp"
#include "omni/msg/stamp_rules.hpp"

namespace omni::controller {

namespace {

constexpr double kStatusPeriod_s = 0.1;
constexpr double kHashFresh_s = 5.0;
// The HAL and the controller arm apart, and the HAL may refuse (no actuator_command yet, an
// actuator test): alone armed, the controller would take off against still motors, and the next
// arm would find it mid-take-off. omni-hal-px4 arms PX4 in two steps of at most 1 s each, then
// reports it at 10 Hz.
constexpr double kHalArmWait_s = 3.0;
// A second HAL's status seen this recently still refuses an arm: ten of its periods.
constexpr double kOtherHalFresh_s = 1.0;
constexpr double kFenceMargin_m = 0.2;
// While landing, the height reference never leads the vehicle by more than
// this, so a vehicle on the ground is pushed down gently, and a blocked
// descent shows as a lasting height error.
constexpr double kLandLead_m = 0.3;
constexpr double kBlockedDescent_m = 0.15;
// Without the HAL's word, a touchdown needs the descent to have been under way
// this long (a hovering vehicle is slow too at the start of a landing), and
// the thrust below this fraction of hover.
constexpr double kTouchdownMinDescent_s = 1.0;
constexpr double kTouchdownThrustFraction = 0.9;
// With no estimate at all the descent cannot be a rate: a constant small downward acceleration on
// the thrust that last held the vehicle (the velocity loop's integrator, frozen). From a few metres
// that touches down at about 1 m/s.
constexpr double kBlindDescentAccel_m_s2 = 0.3;

int failsafe_rank(std::uint8_t f) {
  switch (f) {
    case msg::CONTROLLER_FAILSAFE_LOST_LAND:
      return 4;
    case msg::CONTROLLER_FAILSAFE_HAL:
      return 3;
    case msg::CONTROLLER_FAILSAFE_GEOFENCE:
      return 2;
    case msg::CONTROLLER_FAILSAFE_DEGRADED_HOLD:
      return 1;
    default:
      return 0;
  }
}

const char* estimate_name(std::uint8_t s) {
  switch (s) {
    case msg::ESTIMATE_OK:
      return "ok";
    case msg::ESTIMATE_DEGRADED:
      return "degraded";
    case msg::ESTIMATE_LOST:
      return "lost";
    default:
      return "uninitialised";
  }
}

model::Geofence intersect(const model::Geofence& a, const model::Geofence& b) {
  model::Geofence g;
  g.min_ned_m = a.min_ned_m.cwiseMax(b.min_ned_m);
  g.max_ned_m = a.max_ned_m.cwiseMin(b.max_ned_m);
  return g;
}

}  // namespace

const char* flight_mode_name(std::uint8_t mode) {
  switch (mode) {
    case msg::FLIGHT_DISARMED:
      return "DISARMED";
    case msg::FLIGHT_ARMED_IDLE:
      return "ARMED_IDLE";
    case msg::FLIGHT_TAKEOFF:
      return "TAKEOFF";
    case msg::FLIGHT_HOLD:
      return "HOLD";
    case msg::FLIGHT_MISSION:
      return "MISSION";
    case msg::FLIGHT_LAND:
      return "LAND";
    case msg::FLIGHT_OFFBOARD:
      return "OFFBOARD";
    case msg::FLIGHT_KILLED:
      return "KILLED";
    default:
      return "?";
  }
}

const char* failsafe_name(std::uint8_t failsafe) {
  switch (failsafe) {
    case msg::CONTROLLER_FAILSAFE_NONE:
      return "none";
    case msg::CONTROLLER_FAILSAFE_DEGRADED_HOLD:
      return "degraded";
    case msg::CONTROLLER_FAILSAFE_LOST_LAND:
      return "lost";
    case msg::CONTROLLER_FAILSAFE_GEOFENCE:
      return "geofence";
    case msg::CONTROLLER_FAILSAFE_HAL:
      return "hal";
    default:
      return "?";
  }
}

Controller::Controller(const model::VehicleSpec& vehicle, const ControllerConfig& config,
                       std::string own_schema_hash, std::uint32_t source_id, bool lockstep)
    : config_(config),
      limits_(derive_limits(vehicle)),
      vehicle_fence_(vehicle.geofence),
      fence_(vehicle.geofence),
      cascade_(limits_),
      own_hash_(std::move(own_schema_hash)),
      source_id_(source_id),
      lockstep_(lockstep) {
  hashes_.reserve(16);
  reason_buf_.reserve(128);
}

std::string Controller::describe() const {
  std::string d = flight_mode_name(mode_);
  d += failsafe_ != msg::CONTROLLER_FAILSAFE_NONE
           ? std::string(" failsafe=") + failsafe_name(failsafe_)
           : std::string();
  d += config_.control_mode == msg::CONTROL_MODE_OMNI ? " omni" : " conventional";
  return d;
}

void Controller::set_mode(std::uint8_t mode, const char* why) {
  if (mode != mode_) {
    spdlog::info("flight mode {} -> {}: {}", flight_mode_name(mode_), flight_mode_name(mode), why);
  }
  // An interrupted mission leaves no current waypoint; a completed one keeps
  // its last, with mission_complete.
  if (mode_ == msg::FLIGHT_MISSION && mode != msg::FLIGHT_MISSION && !mission_complete_)
    waypoint_index_ = -1;
  if (motors_off(mode) || mode == msg::FLIGHT_ARMED_IDLE) {
    failsafe_ = msg::CONTROLLER_FAILSAFE_NONE;
    cascade_.reset();
  }
  if (motors_off(mode)) {
    // A mission's fence was that flight's; the next one starts within the vehicle's own.
    fence_ = vehicle_fence_;
    // What a rejected state is answered with from here on: this mode's zero wrench, never a
    // flight's held one (a re-arm while the states are still bad would answer with it).
    for (int i = 0; i < 3; ++i) last_wrench_.force_frd_n[i] = last_wrench_.torque_frd_nm[i] = 0.0;
    last_wrench_.armed = false;
    last_wrench_.status = mode == msg::FLIGHT_KILLED ? msg::WRENCH_KILL : msg::WRENCH_DISARMED;
    rejected_in_a_row_ = 0;
  }
  mode_ = mode;
  phase_start_s_ = now_s_;
  touchdown_since_s_ = -1.0;
  detail_ = why;
  status_dirty_ = true;
}

void Controller::trigger_failsafe(std::uint8_t failsafe, std::uint8_t mode, const char* why) {
  spdlog::warn("failsafe {} -> {}: {}", failsafe_name(failsafe_), failsafe_name(failsafe), why);
  failsafe_ = failsafe;
  failsafe_since_s_ = now_s_;
  status_dirty_ = true;
  if (mode == msg::FLIGHT_LAND) {
    enter_land(why, failsafe == msg::CONTROLLER_FAILSAFE_LOST_LAND);
  } else {
    Eigen::Vector3d p = est_.position_ned_m;
    if (failsafe == msg::CONTROLLER_FAILSAFE_GEOFENCE) {
      const Eigen::Vector3d lo = fence_.min_ned_m.array() + kFenceMargin_m;
      const Eigen::Vector3d hi = fence_.max_ned_m.array() - kFenceMargin_m;
      p = p.cwiseMax(lo).cwiseMin(hi);
      p.z() = std::max(p.z(), takeoff_point_.z() - config_.max_altitude_m + kFenceMargin_m);
    }
    enter_hold(p, yaw_of(est_.attitude), why);
  }
}

void Controller::enter_hold(const Eigen::Vector3d& position, double yaw, const char* why) {
  hold_position_ = position;
  hold_yaw_ = yaw;
  set_mode(msg::FLIGHT_HOLD, why);
}

void Controller::enter_land(const char* why, bool lost) {
  if (mode_ == msg::FLIGHT_LAND && land_lost_ == lost) return;
  const bool was_landing = mode_ == msg::FLIGHT_LAND;
  land_lost_ = lost;
  if (!was_landing) {
    hold_position_ = est_.position_ned_m;
    hold_yaw_ = yaw_of(est_.attitude);
    land_start_z_ = est_.position_ned_m.z();
  }
  set_mode(msg::FLIGHT_LAND, why);
  if (was_landing) land_start_z_ = est_.position_ned_m.z();
}

bool Controller::motors_off(std::uint8_t mode) {
  return mode == msg::FLIGHT_DISARMED || mode == msg::FLIGHT_KILLED;
}

bool Controller::airborne_mode() const {
  return mode_ == msg::FLIGHT_TAKEOFF || mode_ == msg::FLIGHT_HOLD ||
         mode_ == msg::FLIGHT_MISSION || mode_ == msg::FLIGHT_OFFBOARD || mode_ == msg::FLIGHT_LAND;
}

bool Controller::hal_fresh() const {
  return hal_heard_ &&
         (config_.hal_timeout_s <= 0.0 || now_s_ - hal_heard_s_ <= config_.hal_timeout_s);
}

bool Controller::hal_says_on_ground() const {
  // A status gone silent (a landing may be the HAL failsafe's) may still say "on the ground" from
  // before the take-off; one that does not hear its vehicle (a hal-px4 just restarted, before
  // PX4's first status) says its own default.
  return hal_fresh() && hal_.link_ok && hal_.on_ground;
}

bool Controller::hal_failsafe_condition() const {
  if (config_.hal_timeout_s > 0.0 && !hal_fresh()) return true;
  if (!hal_heard_) return false;
  return !hal_.link_ok ||
         (hal_.battery_remaining >= 0.0 && hal_.battery_remaining < config_.battery_low);
}

void Controller::evaluate_failsafes(const msg::VehicleState& s) {
  if (s.status == msg::ESTIMATE_DEGRADED) {
    if (degraded_since_s_ < 0.0) degraded_since_s_ = now_s_;
  } else {
    degraded_since_s_ = -1.0;
  }
  if (!airborne_mode()) return;
  const int rank = failsafe_rank(failsafe_);

  if (s.status == msg::ESTIMATE_LOST || s.status == msg::ESTIMATE_UNINITIALISED) {
    if (rank < 4)
      trigger_failsafe(msg::CONTROLLER_FAILSAFE_LOST_LAND, msg::FLIGHT_LAND,
                       "estimate lost: landing at a fixed descent rate");
    return;
  }
  if (hal_failsafe_condition()) {
    if (rank < 3)
      trigger_failsafe(msg::CONTROLLER_FAILSAFE_HAL, msg::FLIGHT_LAND,
                       "hal link lost, battery low or hal_status silent");
    return;
  }
  const Eigen::Vector3d& p = est_.position_ned_m;
  const bool breach = !fence_.contains(p) || takeoff_point_.z() - p.z() > config_.max_altitude_m ||
                      est_.velocity_ned_m_s.norm() > config_.max_speed_m_s;
  // A landing is already the fence's last action: a breach while landing (a drift over the edge,
  // near which the landing began) must not step back to a hold in the air.
  if (breach && rank < 2 && mode_ != msg::FLIGHT_LAND) {
    trigger_failsafe(msg::CONTROLLER_FAILSAFE_GEOFENCE, msg::FLIGHT_HOLD,
                     "geofence, altitude or speed limit breached");
    return;
  }
  if (failsafe_ == msg::CONTROLLER_FAILSAFE_GEOFENCE && mode_ == msg::FLIGHT_HOLD &&
      now_s_ - failsafe_since_s_ >= config_.fence_land_after_s) {
    enter_land("geofence hold timed out: landing", false);
    return;
  }
  if (degraded_since_s_ >= 0.0) {
    const double degraded_for = now_s_ - degraded_since_s_;
    if (degraded_for >= config_.degraded_land_after_s && mode_ != msg::FLIGHT_LAND && rank <= 1) {
      if (rank < 1) {
        failsafe_ = msg::CONTROLLER_FAILSAFE_DEGRADED_HOLD;
        failsafe_since_s_ = now_s_;
      }
      enter_land("estimate degraded too long: landing", false);
    } else if (degraded_for >= config_.degraded_hold_after_s && rank < 1 &&
               mode_ != msg::FLIGHT_LAND) {
      trigger_failsafe(msg::CONTROLLER_FAILSAFE_DEGRADED_HOLD, msg::FLIGHT_HOLD,
                       "estimate degraded: holding");
    }
  }
}

bool Controller::touchdown() {
  const Eigen::Vector3d& v = est_.velocity_ned_m_s;
  // An uninitialised estimate's zero velocity is filler, not stillness: taken for it, a blind
  // landing would find its touchdown in the air and switch the motors off. Then only the HAL can
  // say the vehicle is down.
  const bool slow = estimate_status_ != msg::ESTIMATE_UNINITIALISED &&
                    v.z() < config_.land_touchdown_speed_m_s &&
                    v.head<2>().norm() < config_.land_touchdown_speed_m_s;
  const bool blocked =
      land_lost_ || ref_.position_ned_m.z() - est_.position_ned_m.z() > kBlockedDescent_m;
  // Pressed onto the ground, the velocity loop winds the thrust below hover.
  const bool light =
      -cascade_.output().force_ned_n.z() < kTouchdownThrustFraction * limits_.hover_thrust_n;
  const bool settled = now_s_ - phase_start_s_ >= kTouchdownMinDescent_s;
  // The HAL's word only while it is heard and hears its vehicle (hal_says_on_ground).
  const bool touching = hal_says_on_ground() || (slow && blocked && light && settled);
  if (!touching) {
    touchdown_since_s_ = -1.0;
    return false;
  }
  if (touchdown_since_s_ < 0.0) touchdown_since_s_ = now_s_;
  return now_s_ - touchdown_since_s_ >= config_.land_touchdown_time_s;
}

void Controller::update_reference() {
  const double t = now_s_ - phase_start_s_;
  ref_.attitude_mode = msg::ATTITUDE_LEVEL;
  ref_.position_valid = ref_.velocity_valid = ref_.acceleration_valid = true;
  ref_.acceleration_ned_m_s2.setZero();
  ref_.yaw_rate_rad_s = 0.0;
  switch (mode_) {
    case msg::FLIGHT_TAKEOFF:
      takeoff_segment_.sample(t, ref_);
      if (t >= takeoff_segment_.duration_s()) {
        Reference end;
        takeoff_segment_.sample(takeoff_segment_.duration_s(), end);
        enter_hold(end.position_ned_m, end.yaw_rad, "take-off height reached");
      }
      break;
    case msg::FLIGHT_MISSION: {
      const auto s = mission_.sample(t, ref_);
      if (s.waypoint_index != waypoint_index_) {
        waypoint_index_ = s.waypoint_index;
        status_dirty_ = true;
      }
      if (s.complete) {
        mission_complete_ = true;
        enter_hold(ref_.position_ned_m, ref_.yaw_rad, "mission complete");
      }
      break;
    }
    case msg::FLIGHT_OFFBOARD:
      if (now_s_ - offboard_heard_s_ > config_.offboard_timeout_s) {
        enter_hold(est_.position_ned_m, yaw_of(est_.attitude), "offboard setpoint lost: holding");
      } else {
        ref_ = offboard_ref_;
      }
      break;
    case msg::FLIGHT_LAND:
      ref_.yaw_rad = hold_yaw_;
      ref_.acceleration_valid = false;
      if (land_lost_ && estimate_status_ == msg::ESTIMATE_UNINITIALISED) {
        // Nothing estimated: the state's velocity, position and attitude are filler (identity,
        // zero). A velocity loop on them would wind its integrator down for as long as the
        // descent lasts, into a fall, and a yaw reference from before would spin the vehicle
        // against an attitude that never moves. So no feedback but the gyro's: the references
        // equal the filler, which leaves the rate loop damping, and the thrust that held the
        // vehicle less a small fixed acceleration.
        ref_.position_valid = false;
        ref_.velocity_valid = false;
        ref_.position_ned_m = est_.position_ned_m;
        ref_.velocity_ned_m_s = est_.velocity_ned_m_s;
        ref_.acceleration_valid = true;
        ref_.acceleration_ned_m_s2 = Eigen::Vector3d(0.0, 0.0, kBlindDescentAccel_m_s2);
        ref_.yaw_rad = yaw_of(est_.attitude);
      } else if (land_lost_) {
        ref_.position_valid = false;
        ref_.position_ned_m = est_.position_ned_m;
        ref_.velocity_ned_m_s = Eigen::Vector3d(0.0, 0.0, config_.lost_descent_m_s);
      } else {
        ref_.position_ned_m = hold_position_;
        ref_.position_ned_m.z() = std::min(land_start_z_ + config_.land_speed_m_s * t,
                                           est_.position_ned_m.z() + kLandLead_m);
        ref_.velocity_ned_m_s = Eigen::Vector3d(0.0, 0.0, config_.land_speed_m_s);
      }
      if (touchdown()) set_mode(msg::FLIGHT_DISARMED, "landed: touchdown detected");
      break;
    case msg::FLIGHT_HOLD:
      ref_.position_ned_m = hold_position_;
      ref_.velocity_ned_m_s.setZero();
      ref_.yaw_rad = hold_yaw_;
      break;
    default:  // on the ground: the reference is where the vehicle is
      ref_.position_ned_m = est_.position_ned_m;
      ref_.velocity_ned_m_s.setZero();
      ref_.yaw_rad = yaw_of(est_.attitude);
      break;
  }
  // A mode entered above (hold after take-off or mission) starts now.
  if (mode_ == msg::FLIGHT_HOLD) {
    ref_.position_ned_m = hold_position_;
    ref_.velocity_ned_m_s.setZero();
    ref_.acceleration_ned_m_s2.setZero();
    ref_.yaw_rad = hold_yaw_;
    ref_.yaw_rate_rad_s = 0.0;
    ref_.position_valid = ref_.velocity_valid = ref_.acceleration_valid = true;
    ref_.attitude_mode = msg::ATTITUDE_LEVEL;
  }
}

void Controller::shift_times(double d) {
  phase_start_s_ += d;
  hal_heard_s_ += d;
  armed_at_s_ += d;
  offboard_heard_s_ += d;
  failsafe_since_s_ += d;
  if (touchdown_since_s_ >= 0.0) touchdown_since_s_ += d;
  if (degraded_since_s_ >= 0.0) degraded_since_s_ += d;
  if (status_published_s_ >= 0.0) status_published_s_ += d;
  for (auto& h : hashes_) h.heard_s += d;
  if (unchecked_service_s_ >= 0.0) unchecked_service_s_ += d;
  if (other_hal_heard_s_ >= 0.0) other_hal_heard_s_ += d;
}

void Controller::fill_reference_msg(const msg::VehicleState& s) {
  msg::TrajectorySetpoint& r = out_.reference;
  r.hdr = msg::answering(s.hdr, ++reference_seq_);
  for (int i = 0; i < 3; ++i) {
    r.position_ned_m[i] = ref_.position_ned_m[i];
    r.velocity_ned_m_s[i] = ref_.velocity_ned_m_s[i];
    r.acceleration_ned_m_s2[i] = ref_.acceleration_ned_m_s2[i];
  }
  r.yaw_rad = ref_.yaw_rad;
  r.yaw_rate_rad_s = ref_.yaw_rate_rad_s;
  const Eigen::Quaterniond& q = cascade_.output().attitude_sp;
  r.attitude_wxyz[0] = q.w();
  r.attitude_wxyz[1] = q.x();
  r.attitude_wxyz[2] = q.y();
  r.attitude_wxyz[3] = q.z();
  r.attitude_mode = ref_.attitude_mode;
  r.position_valid = ref_.position_valid;
  r.velocity_valid = ref_.velocity_valid;
  r.acceleration_valid = ref_.acceleration_valid;
}

const ControllerOutputs& Controller::on_state(const msg::VehicleState& s,
                                              const msg::AllocatorStatus* allocator) {
  out_.has_reference = false;
  out_.status_due = false;
  msg::WrenchSetpoint& w = out_.wrench;
  out_.other_source = false;
  const bool new_clock = have_state_ && s.hdr.clock_id != last_hdr_.clock_id;
  const bool new_stream = !have_state_ || new_clock;
  const char* bad = check_state(s);
  // Not from an uninitialised state: in lockstep the estimator answers a second HAL's imu with
  // one on that HAL's clock, so those alone would meet the armed takeover's condition.
  if (!bad && s.status != msg::ESTIMATE_UNINITIALISED) newest_state_clock_ = s.hdr.clock_id;
  // A new time base is a new HAL (DESIGN.md §2). Armed, the states follow it only once the HAL
  // itself speaks on that clock (a hal-px4 restarted with PX4 still armed says so on hal_status):
  // a state on a clock the HAL is not on is a second writer, whose states would otherwise be
  // flown interleaved with the first's, unjudged.
  if (!bad && new_clock && !motors_off(mode_) &&
      !(hal_heard_ && hal_.hdr.clock_id == s.hdr.clock_id))
    bad = "clock_id changed while armed, and not to the HAL's";
  if (!bad && !new_stream)
    bad = msg::stamp_reason(order_.judge(s.hdr.stamp_ns), "stamp not increasing");
  if (bad) {
    refuse_input("vehicle_state", bad);
    hold_last_wrench(s.hdr, allocator ? allocator->hdr.seq : 0);
    return out_;
  }
  const double stamp_s = static_cast<double>(s.hdr.stamp_ns) * 1e-9;
  double dt = 1e-3;
  if (new_stream) {
    if (have_state_) shift_times(stamp_s - now_s_);
  } else {
    dt = std::clamp(stamp_s - now_s_, 1e-4, 0.02);
  }
  if (!have_state_) {
    hal_heard_s_ = stamp_s;
    status_published_s_ = -1.0;
  }
  have_state_ = true;
  last_hdr_ = s.hdr;
  order_.take(s.hdr.stamp_ns);
  rejected_in_a_row_ = 0;
  out_.answer = true;
  last_reset_count_ = s.reset_count;
  now_s_ = stamp_s;
  estimate_status_ = s.status;
  est_.position_ned_m = Eigen::Vector3d::Map(s.position_ned_m.data());
  est_.velocity_ned_m_s = Eigen::Vector3d::Map(s.velocity_ned_m_s.data());
  est_.attitude = Eigen::Quaterniond(s.attitude_wxyz[0], s.attitude_wxyz[1], s.attitude_wxyz[2],
                                     s.attitude_wxyz[3])
                      .normalized();
  est_.rate_frd_rad_s = Eigen::Vector3d::Map(s.angular_velocity_frd_rad_s.data());

  AllocatorFeedback fb;
  if (allocator && !check_allocator_status(*allocator)) {
    fb.saturated = allocator->saturated;
    fb.unallocated_force_frd_n = Eigen::Vector3d::Map(allocator->unallocated_force_frd_n.data());
    fb.unallocated_torque_frd_nm =
        Eigen::Vector3d::Map(allocator->unallocated_torque_frd_nm.data());
  }

  if (!hal_armed_since_arm_ && now_s_ - armed_at_s_ > kHalArmWait_s) {
    // Taken off (by mode), only a HAL that says it is disarmed is believed: a silent one may be
    // flying, and its silence is the HAL failsafe's to handle, by a landing.
    if (mode_ == msg::FLIGHT_ARMED_IDLE || (airborne_mode() && hal_fresh() && !hal_.armed))
      set_mode(msg::FLIGHT_DISARMED, "the HAL did not arm the motors");
  }
  evaluate_failsafes(s);
  // A take-off asked before the HAL has armed the motors (hal-px4 takes up to 2 s) waits for
  // them: the reference stays at the take-off point and the integrators at zero, so the motors
  // start on a hover demand, not on a climb wound up against rotors that were not turning. Only
  // a HAL heard saying so: a silent one may be flying, and its silence is the failsafe's.
  if (mode_ == msg::FLIGHT_TAKEOFF && !hal_armed_since_arm_ && hal_fresh() && !hal_.armed) {
    phase_start_s_ = now_s_;
    cascade_.reset();
  }
  update_reference();

  w.hdr = msg::answering(s.hdr, ++wrench_seq_);
  w.control_mode = config_.control_mode;
  w.allocator_status_seq = allocator ? allocator->hdr.seq : 0;
  w.source_id = source_id_;
  for (int i = 0; i < 3; ++i) w.force_frd_n[i] = w.torque_frd_nm[i] = 0.0;
  switch (mode_) {
    case msg::FLIGHT_DISARMED:
      w.status = msg::WRENCH_DISARMED;
      w.armed = false;
      break;
    case msg::FLIGHT_KILLED:
      w.status = msg::WRENCH_KILL;
      w.armed = false;
      break;
    case msg::FLIGHT_ARMED_IDLE:
      w.status = msg::WRENCH_ACTIVE;
      w.armed = true;
      break;
    default: {
      const auto& c = cascade_.update(config_, config_.control_mode, ref_, est_, dt, fb);
      bool finite = c.wrench.force_frd_n.allFinite() && c.wrench.torque_frd_nm.allFinite();
      if (finite) {
        for (int i = 0; i < 3; ++i) {
          w.force_frd_n[i] = c.wrench.force_frd_n[i];
          w.torque_frd_nm[i] = c.wrench.torque_frd_nm[i];
        }
      } else {
        // Cannot happen with checked inputs; never let it reach an actuator.
        refuse_input("vehicle_state", "cascade produced a non-finite wrench");
        for (int i = 0; i < 3; ++i) {
          w.force_frd_n[i] = last_wrench_.force_frd_n[i];
          w.torque_frd_nm[i] = last_wrench_.torque_frd_nm[i];
        }
        cascade_.reset();
      }
      w.status =
          failsafe_ != msg::CONTROLLER_FAILSAFE_NONE ? msg::WRENCH_FAILSAFE : msg::WRENCH_ACTIVE;
      w.armed = true;
      break;
    }
  }
  last_wrench_ = w;

  if (!motors_off(mode_)) {
    fill_reference_msg(s);
    out_.has_reference = true;
  }
  if (status_dirty_ || status_published_s_ < 0.0 ||
      now_s_ - status_published_s_ >= kStatusPeriod_s - 1e-9) {
    out_.status = publish_status();
    out_.status_due = true;
  }
  return out_;
}

msg::ControllerStatus Controller::publish_status() {
  msg::ControllerStatus st;
  st.hdr = msg::answering(last_hdr_, ++status_seq_);
  st.flight_mode = mode_;
  st.control_mode = config_.control_mode;
  st.failsafe = failsafe_;
  st.waypoint_index = waypoint_index_;
  st.waypoint_count = static_cast<std::uint32_t>(mission_.waypoint_count());
  st.mission_complete = mission_complete_;
  st.mission_command_id = mission_command_id_;
  st.detail.assign(detail_);
  status_published_s_ = now_s_;
  status_dirty_ = false;
  return st;
}

const char* Controller::judge_side_stamp(msg::StampOrder& order, const msg::StampHeader& hdr,
                                         bool new_clock, const char* not_after) const {
  if (new_clock) return nullptr;
  auto verdict = order.judge(hdr.stamp_ns);
  if (verdict == msg::StampOrder::Verdict::kJumpedAhead && have_state_ &&
      hdr.clock_id == last_hdr_.clock_id && hdr.stamp_ns <= last_hdr_.stamp_ns + kSideStampLeadNs)
    verdict = msg::StampOrder::Verdict::kInOrder;
  return msg::stamp_reason(verdict, not_after);
}

void Controller::take_side_stamp(msg::StampOrder& order, const msg::StampHeader& hdr,
                                 bool new_clock) {
  if (new_clock) order.restart();
  if (hdr.stamp_ns != 0) order.take(hdr.stamp_ns);
}

bool Controller::on_hal_status(const msg::HalStatus& hal) {
  // An old status arriving late would say the motors are still (or no longer) armed; a new
  // clock is a new HAL, swapped in while disarmed.
  const bool new_clock = hal_heard_ && hal.hdr.clock_id != hal_.hdr.clock_id;
  const char* bad = check_hal_status(hal);
  // A second HAL on the domain speaks beside the followed one: followed, its "disarmed" would
  // disarm a vehicle the first one is flying, and its clock have every state refused.
  if (!bad && hal_heard_) {
    auto handover = hal_handover_.judge(hal_.hdr.clock_id, hal.hdr.clock_id, hal.hdr.stamp_ns);
    // Armed, a HAL takes over only once the states are on its clock too: the estimator has then
    // followed its imu, by the same rule on a far denser stream. A stall of the flying HAL's
    // status alone, with a second HAL speaking, is then no takeover either.
    if (handover == msg::ClockHandover::Verdict::kTakeOver && !motors_off(mode_) &&
        newest_state_clock_ != hal.hdr.clock_id)
      handover = msg::ClockHandover::Verdict::kWaiting;
    if (handover == msg::ClockHandover::Verdict::kWaiting) {
      other_hal_heard_s_ = now_s_;
      bad = "another HAL's clock: followed once the current HAL falls silent";
    } else if (handover == msg::ClockHandover::Verdict::kTakeOver) {
      other_hal_heard_s_ = -1.0;
    }
  }
  if (!bad) bad = judge_side_stamp(hal_order_, hal.hdr, new_clock, "stamp before the previous");
  if (bad) {
    refuse_input("hal_status", bad);
    return false;
  }
  take_side_stamp(hal_order_, hal.hdr, new_clock);
  // What the last status that heard its vehicle said, whichever HAL process sent it.
  const bool vehicle_was_armed = vehicle_armed_;
  if (hal.link_ok) vehicle_armed_ = hal.armed;
  hal_ = hal;
  hal_heard_ = true;
  hal_heard_s_ = now_s_;
  if (hal.armed) hal_armed_since_arm_ = true;
  // The HAL owns the motors: once it has disarmed them (its fallback landing ended, a kill,
  // PX4 or a pilot), flying on would only fight it, and the next arm must start from here. Only
  // a HAL that hears its vehicle can say so: a hal-px4 just restarted says "disarmed" until
  // PX4's first status, with PX4 flying on, and what PX4 says then is compared with what was
  // last heard of it, by the old process or the new. (A HAL restarted before it said armed is
  // followed onto its clock, and the arm it never followed is taken back after kHalArmWait_s.)
  if (vehicle_was_armed && !hal.armed && hal.link_ok && !motors_off(mode_))
    set_mode(msg::FLIGHT_DISARMED, "the HAL disarmed the motors");
  return true;
}

bool Controller::on_trajectory_setpoint(const msg::TrajectorySetpoint& sp) {
  const char* bad = check_setpoint(sp);
  // A setpoint older than the one in force (a replay, a late duplicate) would take the
  // reference back and still keep the offboard timeout fed. A new clock is a new sender.
  if (!bad && sp.hdr.clock_id != setpoint_clock_id_) setpoint_order_.restart();
  if (!bad) {
    bad = msg::stamp_reason(setpoint_order_.judge(sp.hdr.stamp_ns),
                            "setpoint stamp older than the one in force");
  }
  if (bad) {
    refuse_input("trajectory_setpoint", bad);
    return false;
  }
  Reference r;
  r.position_ned_m = Eigen::Vector3d::Map(sp.position_ned_m.data());
  r.velocity_ned_m_s = Eigen::Vector3d::Map(sp.velocity_ned_m_s.data());
  r.acceleration_ned_m_s2 = Eigen::Vector3d::Map(sp.acceleration_ned_m_s2.data());
  r.yaw_rad = sp.yaw_rad;
  r.yaw_rate_rad_s = sp.yaw_rate_rad_s;
  r.attitude_mode = sp.attitude_mode;
  if (sp.attitude_mode == msg::ATTITUDE_FIXED)
    r.attitude = Eigen::Quaterniond(sp.attitude_wxyz[0], sp.attitude_wxyz[1], sp.attitude_wxyz[2],
                                    sp.attitude_wxyz[3])
                     .normalized();
  // The cascade flies a fixed attitude as given: an offboard sender may ask for one no further
  // from level than a conventional flight may tilt (a mission's is bounded in its file).
  if (r.attitude_mode == msg::ATTITUDE_FIXED && tilt_of(r.attitude) > config_.tilt_max_rad) {
    refuse_input("trajectory_setpoint", "fixed attitude tilted beyond acceleration.tilt_max_deg");
    return false;
  }
  r.position_valid = sp.position_valid;
  r.velocity_valid = sp.velocity_valid;
  r.acceleration_valid = sp.acceleration_valid;
  if (r.position_valid && !fence_.contains(r.position_ned_m)) {
    refuse_input("trajectory_setpoint", "offboard position outside the geofence");
    return false;
  }
  setpoint_order_.take(sp.hdr.stamp_ns);
  setpoint_clock_id_ = sp.hdr.clock_id;
  offboard_ref_ = r;
  offboard_heard_ = true;
  offboard_heard_s_ = now_s_;
  return true;
}

bool Controller::follows(const msg::VehicleState& s) {
  return estimator_.follows(s.source_id, s.hdr.clock_id, s.hdr.stamp_ns);
}

const ControllerOutputs& Controller::on_other_source(const msg::VehicleState& s) {
  out_.has_reference = false;
  out_.status_due = false;
  out_.other_source = true;
  refuse_input("vehicle_state",
               "from a second estimator on the domain (another source_id): not followed");
  // In lockstep, answered once the followed estimator has missed a step the HAL gave up on
  // (msg::MissedStep), as a rejected state is.
  if (!lockstep_ || !estimator_.answer_refused(s.hdr.clock_id, s.hdr.stamp_ns)) {
    out_.answer = false;
    return out_;
  }
  hold_last_wrench(s.hdr, 0);
  return out_;
}

void Controller::hold_last_wrench(const msg::StampHeader& state_hdr, std::uint64_t allocator_seq) {
  // Keep the last valid behaviour: the last wrench (zero once disarmed or killed, set_mode).
  // The silence past the bound is for a flight to hand over: with motors the HAL has not armed
  // (an arm it refused, or not yet followed) there is none, and the wrench goes on.
  const bool holding = last_wrench_.armed && hal_heard_ && hal_.armed;
  out_.answer = !holding || ++rejected_in_a_row_ <= kHoldRejectedStates;
  msg::WrenchSetpoint& w = out_.wrench;
  w = last_wrench_;
  w.hdr = msg::answering(state_hdr, ++wrench_seq_);
  w.allocator_status_seq = allocator_seq;
  w.source_id = source_id_;
}

void Controller::refuse_input(const char* input, const char* why) {
  ++rejected_;
  last_rejected_input_ = input;
  last_rejection_ = why;
}

bool Controller::check_allocator(const msg::AllocatorStatus& a) {
  // In real time the newest status is the one used: an old one arriving late would feed the
  // integrators' anti-windup with a step long gone.
  const bool new_clock = a.hdr.clock_id != allocator_clock_id_;
  const char* bad = check_allocator_status(a);
  if (!bad) bad = judge_side_stamp(allocator_order_, a.hdr, new_clock, "stamp before the previous");
  if (bad) {
    refuse_input("allocator_status", bad);
    return false;
  }
  allocator_clock_id_ = a.hdr.clock_id;
  take_side_stamp(allocator_order_, a.hdr, new_clock);
  return true;
}

void Controller::on_health(const msg::Health& h) {
  const std::string service(h.service.view());
  const std::string hash(h.schema_hash.view());
  for (auto& e : hashes_) {
    if (e.service == service) {
      // A late health of the service's old process must not say its schema again.
      if (h.hdr.stamp_ns < e.stamp_ns) return refuse_input("health", "stamp before the previous");
      e.hash = hash;
      e.heard_s = now_s_;
      e.stamp_ns = h.hdr.stamp_ns;
      return;
    }
  }
  // Bounded. A full table makes room by forgetting what the check no longer needs (an entry not
  // heard for kHashFresh_s, or one with our own schema), the longest unheard first, and never a
  // fresh mismatch. A newcomer with no room holds arming back: a flood of made-up names must not
  // keep a real service with another schema out of the check.
  constexpr std::size_t kMaxServices = 64;
  if (hashes_.size() < kMaxServices) {
    hashes_.push_back({service, hash, now_s_, h.hdr.stamp_ns});
    return;
  }
  auto room = hashes_.end();
  for (auto it = hashes_.begin(); it != hashes_.end(); ++it) {
    const bool needed = now_s_ - it->heard_s <= kHashFresh_s && it->hash != own_hash_;
    if (!needed && (room == hashes_.end() || it->heard_s < room->heard_s)) room = it;
  }
  if (room == hashes_.end()) {
    unchecked_service_s_ = now_s_;
    return;
  }
  *room = {service, hash, now_s_, h.hdr.stamp_ns};
}

const char* Controller::arming_refusal() {
  if (!have_state_) return "no vehicle_state received yet";
  if (estimate_status_ != msg::ESTIMATE_OK) {
    reason_buf_ = std::string("estimate not ok (") + estimate_name(estimate_status_) + ")";
    return reason_buf_.c_str();
  }
  if (!hal_heard_) return "no hal_status received yet";
  if (!hal_fresh()) return "hal_status stale";
  if (!hal_.ready) return "HAL not ready";
  if (!hal_.on_ground) return "vehicle not on the ground";
  if (!hal_.link_ok) return "HAL link not ok";
  // Both would arm, and take the same commands: which one flies is then a matter of clocks.
  if (other_hal_heard_s_ >= 0.0 && now_s_ - other_hal_heard_s_ <= kOtherHalFresh_s)
    return "a second HAL is on the domain: stop one of them";
  if (hal_.battery_remaining >= 0.0 && hal_.battery_remaining < config_.battery_low)
    return "battery low";
  if (unchecked_service_s_ >= 0.0 && now_s_ - unchecked_service_s_ <= kHashFresh_s) {
    return "more services heard than the schema check holds (64)";
  }
  for (const auto& e : hashes_) {
    if (now_s_ - e.heard_s > kHashFresh_s) continue;
    if (e.hash != own_hash_) {
      reason_buf_ =
          "schema hash mismatch: " + e.service + " has " + e.hash + ", controller " + own_hash_;
      return reason_buf_.c_str();
    }
  }
  return nullptr;
}

std::uint8_t Controller::reject(const char* why, const char*& reason) {
  reason = why;
  return msg::ACK_REJECTED;
}

std::uint8_t Controller::reject_request(const char* why, const char*& reason) {
  // Its own copy: the rejection is kept for the log, and reason_buf_ is written by any command.
  request_reason_ = why;
  refuse_input("command", request_reason_.c_str());
  return reject(request_reason_.c_str(), reason);
}

std::uint8_t Controller::start_mission(const msg::Command& cmd, const char*& reason) {
  Mission m;
  try {
    m = load_mission_file(std::string(cmd.text.view()));
  } catch (const std::exception& e) {
    // The ack's reason holds 128 characters: the file's name, not its directory, before the
    // field and the cause, so a deep path does not push them off the end.
    reason_buf_ = e.what();
    const std::string path(cmd.text.view());
    if (!path.empty() && reason_buf_.starts_with(path)) {
      reason_buf_.replace(0, path.size(), std::filesystem::path(path).filename().string());
    }
    return reject_request(reason_buf_.c_str(), reason);
  }
  model::Geofence fence = m.geofence ? intersect(vehicle_fence_, *m.geofence) : vehicle_fence_;
  // The flight starts where the vehicle is: a fence that leaves it out would be breached at the
  // first state, and the mission acknowledged would become the failsafe's landing.
  if (!fence.contains(hold_position_) || !fence.contains(est_.position_ned_m)) {
    return reject_request("the vehicle is outside the mission's geofence", reason);
  }
  MissionTrack track(m, hold_position_, hold_yaw_, takeoff_point_);
  for (std::size_t i = 0; i < track.waypoint_count(); ++i) {
    const Eigen::Vector3d& p = track.target(i);
    if (!fence.contains(p) || takeoff_point_.z() - p.z() > config_.max_altitude_m) {
      reason_buf_ = "waypoint " + std::to_string(i) + " is outside the geofence or altitude limit";
      return reject_request(reason_buf_.c_str(), reason);
    }
  }
  fence_ = fence;
  mission_ = std::move(track);
  mission_command_id_ = cmd.command_id;
  mission_complete_ = false;
  waypoint_index_ = 0;
  reason_buf_ = "mission " + m.name + ": " + std::to_string(m.waypoints.size()) + " waypoints";
  set_mode(msg::FLIGHT_MISSION, "mission started");
  reason = reason_buf_.c_str();
  return msg::ACK_ACCEPTED;
}

std::uint8_t Controller::judge(const msg::Command& cmd, const char*& reason) {
  reason = "";
  if (!msg::finite_parameters(cmd)) return reject("a parameter is not finite", reason);
  const bool latched = failsafe_ != msg::CONTROLLER_FAILSAFE_NONE;
  switch (cmd.kind) {
    case msg::CMD_ARM: {
      if (mode_ == msg::FLIGHT_ARMED_IDLE || airborne_mode()) {
        // A sender retrying while the HAL refused: the HAL's wait starts again with the retry.
        if (mode_ == msg::FLIGHT_ARMED_IDLE && !hal_armed_since_arm_) armed_at_s_ = now_s_;
        reason = "already armed";
        return msg::ACK_ACCEPTED;
      }
      if (const char* why = arming_refusal()) return reject(why, reason);
      mission_complete_ = false;
      waypoint_index_ = -1;
      takeoff_point_ = est_.position_ned_m;
      armed_at_s_ = now_s_;
      hal_armed_since_arm_ = hal_heard_ && hal_.armed;
      set_mode(msg::FLIGHT_ARMED_IDLE, "armed");
      return msg::ACK_ACCEPTED;
    }
    case msg::CMD_DISARM: {
      // The HAL's word only while it is heard, as for a touchdown: a status gone silent may still
      // say "on the ground" from before the take-off, and this landing be its failsafe's.
      const bool landed_now = mode_ == msg::FLIGHT_LAND && hal_says_on_ground();
      if (mode_ == msg::FLIGHT_DISARMED) {
        reason = "already disarmed";
        return msg::ACK_ACCEPTED;
      }
      if (mode_ == msg::FLIGHT_ARMED_IDLE || mode_ == msg::FLIGHT_KILLED || landed_now) {
        set_mode(msg::FLIGHT_DISARMED, "disarm command");
        return msg::ACK_ACCEPTED;
      }
      return reject("in flight: land first, or kill", reason);
    }
    case msg::CMD_KILL:
      if (motors_off(mode_)) {
        if (mode_ == msg::FLIGHT_KILLED) reason = "already killed";
        if (mode_ == msg::FLIGHT_DISARMED) reason = "disarmed: motors already off";
        return msg::ACK_ACCEPTED;
      }
      set_mode(msg::FLIGHT_KILLED, "kill command: motors off");
      return msg::ACK_ACCEPTED;
    case msg::CMD_TAKEOFF: {
      if (mode_ != msg::FLIGHT_ARMED_IDLE)
        return reject(airborne_mode() ? "already flying" : "not armed", reason);
      const bool asked = cmd.param[0] > 0.0;
      const double h = asked ? cmd.param[0] : config_.takeoff_height_m;
      if (h < 0.2 || h > config_.max_altitude_m) {
        // Only a height the sender asked for is a bad request; the configured one is ours.
        constexpr const char* kOutside = "take-off height outside [0.2 m, failsafe.max_altitude_m]";
        return asked ? reject_request(kOutside, reason) : reject(kOutside, reason);
      }
      const Eigen::Vector3d target = est_.position_ned_m - Eigen::Vector3d(0.0, 0.0, h);
      if (!fence_.contains(target)) return reject("take-off height outside the geofence", reason);
      takeoff_point_ = est_.position_ned_m;
      SegmentLimits lim{config_.takeoff_speed_m_s, config_.mission_accel_max_m_s2, 1.0};
      const double yaw = yaw_of(est_.attitude);
      takeoff_segment_ = JerkLimitedSegment(takeoff_point_, yaw, target, yaw, lim);
      cascade_.reset();
      set_mode(msg::FLIGHT_TAKEOFF, "take-off");
      return msg::ACK_ACCEPTED;
    }
    case msg::CMD_LAND:
      if (mode_ == msg::FLIGHT_LAND) {
        reason = "already landing";
        return msg::ACK_ACCEPTED;
      }
      if (!airborne_mode()) return reject("not flying", reason);
      enter_land("land command", false);
      return msg::ACK_ACCEPTED;
    case msg::CMD_HOLD:
      if (!airborne_mode()) return reject("not flying", reason);
      if (latched) return reject("failsafe active: only land or kill", reason);
      if (mode_ == msg::FLIGHT_HOLD) {
        reason = "already holding";
        return msg::ACK_ACCEPTED;
      }
      enter_hold(est_.position_ned_m, yaw_of(est_.attitude), "hold command");
      return msg::ACK_ACCEPTED;
    case msg::CMD_MISSION:
      if (mode_ != msg::FLIGHT_HOLD && mode_ != msg::FLIGHT_MISSION)
        return reject("a mission starts from hold (take off first)", reason);
      if (latched) return reject("failsafe active: only land or kill", reason);
      if (mode_ == msg::FLIGHT_MISSION) {
        hold_position_ = ref_.position_ned_m;
        hold_yaw_ = ref_.yaw_rad;
      }
      return start_mission(cmd, reason);
    case msg::CMD_OFFBOARD:
      if (mode_ != msg::FLIGHT_HOLD && mode_ != msg::FLIGHT_MISSION)
        return reject("offboard starts from hold or mission", reason);
      if (latched) return reject("failsafe active: only land or kill", reason);
      if (!offboard_heard_ || now_s_ - offboard_heard_s_ > config_.offboard_timeout_s)
        return reject("no fresh trajectory_setpoint", reason);
      set_mode(msg::FLIGHT_OFFBOARD, "offboard");
      return msg::ACK_ACCEPTED;
    case msg::CMD_SET_MODE: {
      const double m = cmd.param[0];
      if (m != msg::CONTROL_MODE_OMNI && m != msg::CONTROL_MODE_CONVENTIONAL)
        return reject_request("param[0] must be 0 (omni) or 1 (conventional)", reason);
      if (latched) return reject("failsafe active: only land or kill", reason);
      if (airborne_mode() && mode_ != msg::FLIGHT_HOLD)
        return reject("the control mode changes on the ground or in hold only", reason);
      if (config_.control_mode != static_cast<std::uint8_t>(m)) {
        config_.control_mode = static_cast<std::uint8_t>(m);
        spdlog::info("control mode -> {}", m == msg::CONTROL_MODE_OMNI ? "omni" : "conventional");
        detail_ = m == msg::CONTROL_MODE_OMNI ? "control mode omni" : "control mode conventional";
        status_dirty_ = true;
      }
      return msg::ACK_ACCEPTED;
    }
    case msg::CMD_SET_PARAM: {
      const std::string name(cmd.text.view());
      if (name == "control_mode") {
        msg::Command as_mode = cmd;
        as_mode.kind = msg::CMD_SET_MODE;
        return judge(as_mode, reason);
      }
      // A gain changed under a failsafe landing would change the landing the ladder chose.
      if (latched) return reject("failsafe active: only land or kill", reason);
      try {
        set_param(config_, name, cmd.param[0]);
      } catch (const ConfigError& e) {
        reason_buf_ = e.what();
        return reject_request(reason_buf_.c_str(), reason);
      }
      spdlog::info("parameter {} = {}", name, cmd.param[0]);
      return msg::ACK_ACCEPTED;
    }
    default:
      reason = "not a controller command";
      return msg::ACK_UNSUPPORTED;
  }
}

}  // namespace omni::controller
