#ifndef OMNI_HAL_PX4_HAL_PX4_SERVICE_HPP
#define OMNI_HAL_PX4_HAL_PX4_SERVICE_HPP

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omni/bus/node.hpp"
#include "omni/hal_px4/actuator_mapping.hpp"
#include "omni/hal_px4/battery_monitor.hpp"
#include "omni/hal_px4/offboard_link.hpp"
#include "omni/hal_px4/px4_clock.hpp"
#include "omni/hal_px4/px4_plausibility.hpp"
#include "omni/hal_px4/px4_topics.hpp"
#include "omni/hal_sim/actuator_command_gate.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/all.hpp"
#include "omni/msg/mocap_pose_check.hpp"
#include "omni/msg/repeat_filter.hpp"
#include "omni/msg/stamp_order.hpp"
#include "omni/runtime/command_intake.hpp"
#include "omni/runtime/health_reporter.hpp"
#include "omni/runtime/logging.hpp"
#include "omni/runtime/stall_report.hpp"

namespace omni::hal_px4 {

struct HalPx4Options {
  // The service's --name: the commands it takes and the name its acks carry, so that omnictl
  // tells two hal-px4 processes apart.
  std::string name = "hal-px4";
  std::string px4_namespace;  // "" = rt/fmu/..., else rt/<ns>/fmu/...
  LinkConfig link;
  std::uint32_t clock_id = 1;
  bool forward_mocap = true;  // mocap_pose -> fmu/in/vehicle_visual_odometry
  // The estimator's bounds for a pose (its config's limits), so PX4's EKF2 is fed the poses the
  // graph's estimator takes and no other.
  msg::MocapPoseLimits mocap_limits;
  std::uint64_t max_pose_lead_ns = 100'000'000;  // a pose stamped further ahead of the imu
  // Against the PX4 emulator in lockstep: PX4 time is the graph clock, every rule runs on the
  // data time of the last SensorCombined, and every accepted actuator_command is answered with
  // one ActuatorMotors/ActuatorServos pair (NaN while not flying) naming its SensorCombined.
  bool lockstep = false;
};

// omni-hal-px4: the graph's HAL contract (in actuator_command, command; out
// imu, actuator_feedback, hal_status, command_ack) over PX4's uXRCE-DDS bridge.
// Everything runs on the node's executor thread.
class HalPx4Service {
 public:
  HalPx4Service(bus::Node& node, runtime::HealthReporter& health, const model::VehicleSpec& vehicle,
                HalPx4Options options);

  msg::HalStatus status(std::uint64_t now_ns) const;
  const OffboardLink& link() const { return link_; }

 private:
  void on_tick();
  void repeat_unanswered_step();
  void on_sensor_combined(const px4::SensorCombined_& s);
  void on_vehicle_status(const px4::VehicleStatus_& s);
  void on_actuator_command(const msg::ActuatorCommand& cmd);
  void on_command(const msg::Command& cmd);
  void on_mocap(const msg::MocapPose& pose);
  void flush(OffboardLink::Outbox& out, std::uint64_t now_ns);
  // Every answer to a command goes out here, so that a repeat of the command gets the newest.
  void send_ack(const msg::CommandAck& ack);
  void publish_setpoints(const px4::ActuatorMotors_& motors, const px4::ActuatorServos_& servos,
                         std::uint64_t now_ns);
  void publish_status(std::uint64_t now_ns);
  void reject_input(const std::string& why);
  // Logs a PX4 reboot that restarted the connect-time check, once each.
  void note_plausibility_restart();
  std::uint64_t px4_sample_for(std::uint64_t origin_ns) const;
  // The time every rule runs on: data time in lockstep, CLOCK_MONOTONIC otherwise.
  std::uint64_t now_ns() const;
  // The HAL's time as its inputs are judged: the later of its clock and its newest imu's stamp,
  // since mapped PX4 stamps may run a little ahead of this host's clock.
  std::uint64_t hal_time_ns(std::uint64_t now_ns) const {
    return std::max(now_ns, last_imu_stamp_ns_);
  }
  // Real time only: in lockstep a silent PX4 is time standing still, not a fault.
  bool sensors_fresh(std::uint64_t now_ns) const;
  bool on_actuator_test(const msg::Command& cmd, std::uint64_t now_ns);
  // A test sent and not answered, or accepted and not yet timed out. PX4 overrides the output
  // only while disarmed (mixer_module), so a test still running at an arm would take the motor
  // again at the disarm after a short flight: an arm waits for it.
  bool actuator_test_running(std::uint64_t now_ns) const;
  struct PendingTest {
    msg::Command cmd;
    std::uint64_t sent_ns = 0;
    int function = 0;  // PX4's output function, as sent in param5
    std::uint64_t duration_ns = 0;
  };
  // PX4 accepted (`confirmed`), or may have accepted, `test`.
  void note_test_running(const PendingTest& test, std::uint64_t now_ns, bool confirmed);
  void forget_finished_tests(std::uint64_t now_ns);
  // Tells PX4 to release every output still under test (a kill), as a zero timeout does.
  void release_actuator_tests(std::uint64_t now_ns);
  void send_actuator_test(float value, float timeout_s, int function, std::uint64_t now_ns);

  bus::Node& node_;
  runtime::HealthReporter& health_;
  HalPx4Options options_;
  ActuatorMapping mapping_;
  hal_sim::ActuatorCommandGate gate_;
  OffboardLink link_;
  Px4Clock clock_;
  Px4Plausibility plausibility_;
  int plausibility_restarts_seen_ = 0;
  Px4Topics topics_;

  bus::Publisher<px4::OffboardControlMode_> heartbeat_pub_;
  bus::Publisher<px4::ActuatorMotors_> motors_pub_;
  bus::Publisher<px4::ActuatorServos_> servos_pub_;
  bus::Publisher<px4::VehicleCommand_> vehicle_command_pub_;
  bus::Publisher<px4::VehicleOdometry_> visual_odometry_pub_;
  bus::Publisher<msg::Imu> imu_pub_;
  bus::Publisher<msg::ActuatorFeedback> feedback_pub_;
  bus::Publisher<msg::HalStatus> status_pub_;
  bus::Publisher<msg::CommandAck> ack_pub_;
  runtime::CommandIntake commands_;

  // The PX4 stamp of each recent imu, so ActuatorMotors.timestamp_sample can
  // name the SensorCombined its command answers (PX4's lockstep pairing).
  struct StampPair {
    std::uint64_t graph_ns = 0;
    std::uint64_t px4_us = 0;
  };
  std::array<StampPair, 64> recent_{};
  std::size_t recent_next_ = 0;

  std::uint64_t imu_seq_ = 0;
  std::uint64_t last_imu_stamp_ns_ = 0;  // of the last imu published
  std::uint64_t feedback_seq_ = 0;
  std::uint64_t status_seq_ = 0;
  std::uint64_t last_setpoint_ns_ = 0;
  std::uint64_t last_status_pub_ns_ = 0;
  std::uint64_t rejected_commands_ = 0;
  BatteryMonitor battery_;
  // In real time, a gap this long in sensor_combined (a few samples at any IMU_INTEG_RATE)
  // means the graph has no imu: the HAL is not ready, and says so, until it flows again.
  static constexpr std::uint64_t kSensorSilence_ns = 100'000'000;
  std::uint64_t sensor_heard_ns_ = 0;
  bool sensors_were_fresh_ = false;
  std::uint64_t stalled_seen_ns_ = 0;
  Px4Clock::Method logged_method_ = Px4Clock::Method::kNone;
  runtime::RateLimitedLog reject_log_;
  runtime::RateLimitedLog input_log_;
  runtime::StallReport stall_report_{"hal-px4", "the graph by the command deadline"};
  msg::StampOrder sensor_order_{/*equal_allowed=*/false};
  // Lockstep bookkeeping.
  std::uint64_t data_now_ns_ = 0;
  std::uint64_t last_mocap_seq_ = 0;
  // Of the poses forwarded: later only, however much later (a tracking gap), as the estimator.
  msg::StampOrder mocap_order_{false, UINT64_MAX};
  std::uint64_t awaiting_answer_us_ = 0;  // SensorCombined not answered yet, 0 = none
  bool answered_once_ = false;
  std::uint64_t missed_steps_ = 0;
  // The pipeline reads its hops best effort (bus::qos::kLockstepChain): an imu not answered
  // within kStepRepeat is said again, and a command said again is not passed on twice.
  msg::Imu last_imu_{};
  std::chrono::steady_clock::time_point imu_written_{};
  std::uint64_t step_repeats_ = 0;
  runtime::RateLimitedLog repeat_log_;
  msg::RepeatFilter commands_heard_;
  // An actuator test forwarded to PX4, answered when PX4 acks it.
  std::optional<PendingTest> actuator_test_;
  struct RunningTest {
    int function = 0;
    std::uint64_t end_ns = 0;
  };
  // PX4 tests outputs side by side, one per function; at most every motor and servo output.
  std::vector<RunningTest> running_tests_;
};

}  // namespace omni::hal_px4

#endif
