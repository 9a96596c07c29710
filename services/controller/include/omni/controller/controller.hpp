#ifndef OMNI_CONTROLLER_CONTROLLER_HPP
#define OMNI_CONTROLLER_CONTROLLER_HPP

// The controller service's logic without DDS: flight modes, failsafes,
// references (take-off, hold, mission, land, offboard) and the cascade.
//
// Flight modes (msg::FLIGHT_*):
//   DISARMED --ARM--> ARMED_IDLE --TAKEOFF--> TAKEOFF --(at height)--> HOLD
//   HOLD --MISSION--> MISSION --(last hold done)--> HOLD (mission_complete)
//   HOLD/MISSION --OFFBOARD--> OFFBOARD (needs a fresh trajectory_setpoint)
//   TAKEOFF/HOLD/MISSION/OFFBOARD --LAND--> LAND --(touchdown)--> DISARMED
//   TAKEOFF/MISSION/OFFBOARD/LAND --HOLD--> HOLD
//   ARMED_IDLE --DISARM--> DISARMED; any --KILL--> KILLED --DISARM--> DISARMED
// Failsafe ladder (flying modes only; latched until disarmed, while latched
// only LAND, KILL and, on the ground, DISARM are accepted):
//   estimate LOST/UNINITIALISED -> land at failsafe.lost_descent_m_s, level,
//                                  no position loop (LOST_LAND)
//   hal link lost, low battery, hal_status silent -> LAND (HAL)
//   geofence / max altitude / max speed breached -> HOLD, LAND after
//                                  failsafe.fence_land_after_s (GEOFENCE)
//   estimate DEGRADED longer than degraded_hold_after_s -> HOLD, longer than
//                                  degraded_land_after_s -> LAND (DEGRADED_HOLD)
// Time is data time: the stamps of vehicle_state.
//
// on_state() allocates nothing; commands may (a mission file is read then).

#include <cstdint>
#include <string>
#include <vector>

#include "omni/controller/cascade.hpp"
#include "omni/controller/control_types.hpp"
#include "omni/controller/controller_config.hpp"
#include "omni/controller/jerk_limited_segment.hpp"
#include "omni/controller/mission.hpp"
#include "omni/controller/vehicle_limits.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/allocator_status.hpp"
#include "omni/msg/clock_handover.hpp"
#include "omni/msg/command.hpp"
#include "omni/msg/controller_status.hpp"
#include "omni/msg/health.hpp"
#include "omni/msg/source_follower.hpp"
#include "omni/msg/stamp_order.hpp"
#include "omni/msg/trajectory_setpoint.hpp"
#include "omni/msg/vehicle_state.hpp"
#include "omni/msg/wrench_setpoint.hpp"

namespace omni::controller {

const char* flight_mode_name(std::uint8_t mode);
const char* failsafe_name(std::uint8_t failsafe);

struct ControllerOutputs {
  msg::WrenchSetpoint wrench{};
  // False once more than Controller::kHoldRejectedStates states in a row were rejected while
  // the wrench was armed: no wrench goes out, so the HAL's command watchdog (or, in lockstep, its
  // missed steps) starts the HAL's own landing. Nothing here can fly the vehicle without a
  // state, and holding the last wrench on would fly it open loop.
  bool answer = true;
  // The state came from an estimator not followed: refused, and answered only in lockstep.
  bool other_source = false;
  bool has_reference = false;  // not while disarmed or killed
  msg::TrajectorySetpoint reference{};
  bool status_due = false;  // on a change, and at 10 Hz of data time
  msg::ControllerStatus status{};
};

class Controller {
 public:
  static constexpr int kHoldRejectedStates = 50;
  // hal_status on a new clock, in a row, with none from the followed HAL among them, and as wide
  // by their stamps, before it is followed (msg::ClockHandover): four of a 10 Hz status. Armed,
  // the states must be on that clock too.
  static constexpr std::uint32_t kHalTakeoverStatuses = 3;
  static constexpr std::uint64_t kHalTakeoverSpanNs = 250'000'000;

  // vehicle_state from another estimator's source_id than the followed one's, in a row and as
  // wide by their stamps, before that estimator is followed: as the allocator takes a new
  // controller's wrenches (a restarted estimator, the old one silent).
  static constexpr std::uint32_t kEstimatorTakeoverStates = 20;
  static constexpr std::uint64_t kEstimatorTakeoverSpanNs = 250'000'000;

  // `source_id` goes in every wrench: a second controller on the domain has its own, and the
  // allocator follows one of them (runtime::fresh_clock_id, at the service's start). `lockstep`:
  // see on_other_source.
  Controller(const model::VehicleSpec& vehicle, const ControllerConfig& config,
             std::string own_schema_hash, std::uint32_t source_id = 0, bool lockstep = false);

  // One output set per state (DESIGN.md §5 rule 1), but for the bound on rejected states
  // (ControllerOutputs::answer). `allocator` is
  // the allocator_status this state pairs with (lockstep: the one answering
  // the previous wrench), or nullptr.
  const ControllerOutputs& on_state(const msg::VehicleState& state,
                                    const msg::AllocatorStatus* allocator);
  // Whether `state` comes from the estimator followed, or from one that takes over with it: judged
  // before anything else, the lockstep gate included, which pairs one stream's states. A state it
  // refuses goes to on_other_source instead of on_state.
  bool follows(const msg::VehicleState& state);
  std::uint32_t followed_estimator() const { return estimator_.source_id(); }
  std::uint32_t refused_estimator() const { return estimator_.refused_source_id(); }
  // A second estimator's state: refused and counted, and answered only in lockstep once the
  // followed estimator has missed a step (ControllerOutputs::answer).
  const ControllerOutputs& on_other_source(const msg::VehicleState& state);

  // Side inputs; each returns false (and counts it) when rejected.
  bool on_hal_status(const msg::HalStatus& hal);
  bool on_trajectory_setpoint(const msg::TrajectorySetpoint& sp);
  bool check_allocator(const msg::AllocatorStatus& a);
  void on_health(const msg::Health& h);

  // The ack's result for a command addressed to the controller; `reason`
  // points at text that lives until the next call.
  std::uint8_t judge(const msg::Command& cmd, const char*& reason);

  // The status as it stands, stamped with the last state's header; counts as
  // published. Used by the service after a command changed it.
  msg::ControllerStatus publish_status();
  // Whether something changed the status since the last publication.
  bool status_dirty() const { return status_dirty_; }

  std::uint8_t flight_mode() const { return mode_; }
  std::uint8_t failsafe() const { return failsafe_; }
  std::uint8_t control_mode() const { return config_.control_mode; }
  const ControllerConfig& config() const { return config_; }
  const Cascade& cascade() const { return cascade_; }
  const Reference& reference() const { return ref_; }
  std::uint64_t rejected_inputs() const { return rejected_; }
  const char* last_rejection() const { return last_rejection_; }
  // The topic the last refused input came on.
  const char* last_rejected_input() const { return last_rejected_input_; }
  // "MODE failsafe=X": for health detail.
  std::string describe() const;
  const Eigen::Vector3d& takeoff_point() const { return takeoff_point_; }

 private:
  void refuse_input(const char* input, const char* why);
  // A refused state's answer: the last wrench, within the bound on how many in a row are held.
  void hold_last_wrench(const msg::StampHeader& state_hdr, std::uint64_t allocator_seq);
  void set_mode(std::uint8_t mode, const char* why);
  void trigger_failsafe(std::uint8_t failsafe, std::uint8_t mode, const char* why);
  void enter_hold(const Eigen::Vector3d& position, double yaw, const char* why);
  void enter_land(const char* why, bool lost);
  void evaluate_failsafes(const msg::VehicleState& s);
  void update_reference();
  bool touchdown();
  // Disarmed or killed: the modes whose wrench is zero and unarmed.
  static bool motors_off(std::uint8_t mode);
  bool airborne_mode() const;
  const char* arming_refusal();
  std::uint8_t reject(const char* why, const char*& reason);
  // A command asking for what cannot be (a parameter out of its range, one that does not
  // exist): refused, and counted as a rejected input, unlike a refusal for the flight's state.
  std::uint8_t reject_request(const char* why, const char*& reason);
  void fill_reference_msg(const msg::VehicleState& s);
  std::uint8_t start_mission(const msg::Command& cmd, const char*& reason);
  void shift_times(double d);
  // A hal_status heard within failsafe.hal_timeout_s (or ever, with the timeout off).
  bool hal_fresh() const;
  // The order of a side input on the HAL's clock (hal_status, allocator_status). A stamp far
  // ahead of its stream's last (its sender restarted after a gap) is taken at once when the
  // states have got there too, which StampOrder alone cannot know. Nothing is judged on a new
  // clock, which starts over once its sample is taken.
  const char* judge_side_stamp(msg::StampOrder& order, const msg::StampHeader& hdr, bool new_clock,
                               const char* not_after) const;
  // Stamp 0 is "no stamp" (hal-px4 in lockstep before PX4's first sample): judged, never the
  // stream's last.
  static void take_side_stamp(msg::StampOrder& order, const msg::StampHeader& hdr, bool new_clock);
  static constexpr std::uint64_t kSideStampLeadNs = 100'000'000;
  bool hal_failsafe_condition() const;
  bool hal_says_on_ground() const;

  ControllerConfig config_;
  VehicleLimits limits_;
  model::Geofence vehicle_fence_;
  model::Geofence fence_;
  Cascade cascade_;
  std::string own_hash_;
  std::uint32_t source_id_;
  bool lockstep_;
  // The estimator followed: a second one beside it answers the same imu, and its uninitialised
  // states, flown between the followed one's, had the controller land the vehicle.
  msg::SourceFollower estimator_{kEstimatorTakeoverStates, kEstimatorTakeoverSpanNs};
  ControllerOutputs out_;

  std::uint8_t mode_ = msg::FLIGHT_DISARMED;
  std::uint8_t failsafe_ = msg::CONTROLLER_FAILSAFE_NONE;
  std::uint64_t wrench_seq_ = 0;
  std::uint64_t status_seq_ = 0;
  std::uint64_t reference_seq_ = 0;

  // Stream state.
  bool have_state_ = false;
  msg::StampHeader last_hdr_{};
  msg::StampOrder order_{/*equal_allowed=*/false};
  msg::StampOrder setpoint_order_{/*equal_allowed=*/true};
  std::uint32_t setpoint_clock_id_ = 0;
  std::uint32_t last_reset_count_ = 0;
  double now_s_ = 0.0;  // data time of the last valid state
  std::uint8_t estimate_status_ = msg::ESTIMATE_UNINITIALISED;
  Estimate est_;
  msg::WrenchSetpoint last_wrench_{};
  int rejected_in_a_row_ = 0;

  // Side inputs.
  bool hal_heard_ = false;
  msg::HalStatus hal_{};
  msg::StampOrder hal_order_{/*equal_allowed=*/true};  // a paused HAL repeats its stamp
  // A lockstep allocator says a status again when its wrench is said again.
  msg::StampOrder allocator_order_{/*equal_allowed=*/true};
  std::uint32_t allocator_clock_id_ = 0;  // 0: none heard
  double hal_heard_s_ = 0.0;
  msg::ClockHandover hal_handover_{kHalTakeoverStatuses, kHalTakeoverSpanNs};
  // Of the newest well-formed state with an estimate in it, taken or not.
  std::uint32_t newest_state_clock_ = 0;
  // When a HAL on a clock not followed last spoke; -1 once it took over, or none was heard.
  double other_hal_heard_s_ = -1.0;
  // The last arm, and whether the HAL has said armed since: an arm it does not follow is taken
  // back (kHalArmWait_s).
  double armed_at_s_ = 0.0;
  bool hal_armed_since_arm_ = false;
  bool vehicle_armed_ = false;  // the armed flag of the last hal_status with link_ok
  bool offboard_heard_ = false;
  Reference offboard_ref_;
  double offboard_heard_s_ = 0.0;
  struct HashEntry {
    std::string service;
    std::string hash;
    double heard_s = 0.0;
    std::uint64_t stamp_ns = 0;  // the health's own (CLOCK_MONOTONIC on this computer)
  };
  std::vector<HashEntry> hashes_;
  double unchecked_service_s_ = -1.0;  // when a service last found the table full of needed ones

  // Reference generation.
  Reference ref_;
  double phase_start_s_ = 0.0;
  Eigen::Vector3d takeoff_point_ = Eigen::Vector3d::Zero();
  JerkLimitedSegment takeoff_segment_;
  Eigen::Vector3d hold_position_ = Eigen::Vector3d::Zero();
  double hold_yaw_ = 0.0;
  MissionTrack mission_;
  int waypoint_index_ = -1;
  bool mission_complete_ = false;
  std::uint64_t mission_command_id_ = 0;
  double land_start_z_ = 0.0;
  bool land_lost_ = false;
  double touchdown_since_s_ = -1.0;
  double degraded_since_s_ = -1.0;
  double failsafe_since_s_ = 0.0;

  // Status publication.
  bool status_dirty_ = true;
  double status_published_s_ = -1.0;
  std::string detail_ = "started";
  std::uint64_t rejected_ = 0;
  const char* last_rejection_ = "";
  const char* last_rejected_input_ = "";
  std::string reason_buf_;
  std::string request_reason_;
};

}  // namespace omni::controller

#endif
