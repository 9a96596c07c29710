#ifndef OMNI_HAL_PX4_OFFBOARD_LINK_HPP
#define OMNI_HAL_PX4_OFFBOARD_LINK_HPP

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "omni/hal_sim/step_pairing.hpp"
#include "omni/msg/command.hpp"
#include "omni/msg/stamp_order.hpp"
#include "px4_msgs/msg/VehicleCommand.hpp"
#include "px4_msgs/msg/VehicleCommandAck.hpp"
#include "px4_msgs/msg/VehicleStatus.hpp"

namespace omni::hal_px4 {

// What the HAL does when the graph's actuator_command goes stale in flight.
enum class StaleFallback : std::uint8_t { kLand, kHold };

struct LinkConfig {
  std::uint64_t heartbeat_period_ns = 50'000'000;  // OffboardControlMode at 20 Hz
  // PX4 needs more than 1 s of heartbeat before it allows offboard or arming
  // (commander: offboard_control_mode must be fresh and the mode "available").
  std::uint64_t warmup_ns = 1'100'000'000;
  std::uint64_t command_deadline_ns = 50'000'000;
  // In real time, the period the caller ticks at (0: ticks follow PX4's data, as in lockstep).
  // A tick this much later than its period means the HAL's process itself was not run, so the
  // commands that came meanwhile have not been read: that stretch is not held against the graph
  // (the same rule as hal-sim's, CommandWatchdog::excuse), at most one deadline between commands.
  std::uint64_t tick_period_ns = 0;
  std::uint64_t stall_excused_from_ns = 20'000'000;
  std::uint64_t ack_timeout_ns = 1'000'000'000;
  std::uint64_t status_timeout_ns = 1'000'000'000;
  StaleFallback fallback = StaleFallback::kLand;
  std::uint8_t target_system = 1;
  std::uint8_t target_component = 1;
  std::uint8_t source_system = 1;
  std::uint16_t source_component = 191;  // MAV_COMP_ID_ONBOARD_COMPUTER
};

// The offboard handshake and its safety rules, as pure logic over data time
// (the graph clock): no DDS, so every rule is testable with made-up times.
//
//   connecting --status+plausible--> ready --CMD_ARM--> starting
//   connecting: no heartbeat yet. A PX4 found armed in offboard there (the HAL restarted in the
//             air) goes at once to fallback.
//   starting: DO_SET_MODE offboard (176, p1 1, p2 6), then ARM (400, p1 1),
//             each awaiting its VehicleCommandAck --> active
//   active: setpoints flow. PX4 leaves offboard (pilot, PX4 failsafe) -->
//           taken_over; actuator_command stale --> fallback (Land or Hold is
//           commanded). Both stop the setpoints at once and stay until an
//           explicit CMD_ARM re-enters. PX4 disarming --> ready.
//   taken_over, fallback, refused, and ready while PX4 is armed in another mode (a pilot
//           flying it): no heartbeat either, so PX4 soon stops offering offboard (COM_OF_LOSS_T)
//           and a pilot cannot switch into a mode no setpoint comes for. The CMD_ARM of a
//           re-entry runs the heartbeat's warm-up again before DO_SET_MODE, and returns to the
//           phase it came from if PX4 refuses or the link goes meanwhile. A re-entry of an
//           airborne PX4 flies the graph's setpoints from the moment PX4 says offboard, whoever
//           switched it: PX4 otherwise holds the last outputs it had until the arm's ack.
class OffboardLink {
 public:
  enum class Phase : std::uint8_t {
    kConnecting,
    kRefused,
    kReady,
    kStarting,
    kActive,
    kTakenOver,
    kFallback,
  };

  struct Outbox {
    std::vector<px4_msgs::msg::dds_::VehicleCommand_> commands;
    std::vector<msg::CommandAck> acks;  // final answers to our commands
    std::vector<std::string> events;    // for the log and hal_status
  };

  // Fixed once the link is built: the command watchdog takes its deadline from it then.
  const LinkConfig config;

  explicit OffboardLink(LinkConfig config, std::string responder = "hal-px4");

  // Time passes: heartbeat bookkeeping, ack timeouts, stale commands.
  void on_tick(std::uint64_t now_ns, Outbox& out);
  // Set by the caller when the heartbeat has been published.
  void heartbeat_sent(std::uint64_t now_ns);
  bool heartbeat_due(std::uint64_t now_ns) const;
  // PX4 rebooted, or the link was down (on_vehicle_status sees that): PX4 heard none of the
  // heartbeat sent before, so the warm-up it needs runs again from now, and until then the HAL is
  // not ready rather than sending an arm PX4 refuses.
  void on_px4_restart(std::uint64_t now_ns);

  // Why the status was refused, or nullptr once taken. PX4's own clock orders its statuses: a
  // late old one ("disarmed", another nav_state) would take the link out of offboard in flight.
  const char* on_vehicle_status(const px4_msgs::msg::dds_::VehicleStatus_& s, std::uint64_t now_ns,
                                Outbox& out);
  // PX4 addresses an ack to the command's sender; one for another sender's command (a ground
  // station's arm or disarm, the same command number) must not answer ours.
  bool addressed_to_us(const px4_msgs::msg::dds_::VehicleCommandAck_& ack) const {
    return ack.target_system == config.source_system &&
           ack.target_component == config.source_component;
  }
  // `ack_graph_ns`: the ack's PX4 timestamp on the graph clock, once the clock is known. An ack
  // stamped before the pending command went out (by more than kAckClockSlackNs, the clock's
  // error) answers an earlier one: a disarm that timed out shares the arm's command number.
  static constexpr std::uint64_t kAckClockSlackNs = 10'000'000;
  static bool answers_earlier(std::optional<std::uint64_t> ack_graph_ns, std::uint64_t sent_ns) {
    return ack_graph_ns && *ack_graph_ns + kAckClockSlackNs < sent_ns;
  }
  void on_ack(const px4_msgs::msg::dds_::VehicleCommandAck_& ack, std::uint64_t now_ns, Outbox& out,
              std::optional<std::uint64_t> ack_graph_ns = std::nullopt);
  void on_actuator_command(std::uint64_t now_ns);
  // Whether the graph's newest actuator_command is armed: an armed, flying PX4 is only taken into
  // offboard by a graph that would fly it.
  void set_graph_armed(bool armed) { graph_armed_ = armed; }
  // The data did not decode as PX4 1.16: refuse for good.
  void refuse(const std::string& reason, Outbox& out);
  void plausible() { plausible_ = true; }
  // Whether PX4's IMU reaches the graph (the caller judges it in real time; always in lockstep).
  // Without it CMD_ARM is refused: the graph would fly with nothing to estimate from. Until
  // the caller says so, there is no IMU: a caller that forgets cannot arm.
  void set_sensors_fresh(bool fresh) { sensors_fresh_ = fresh; }
  bool sensors_fresh() const { return sensors_fresh_; }

  // The immediate ack result for a graph command; a command that needs PX4
  // answers ACK_IN_PROGRESS here and its final ack comes through the Outbox.
  std::uint8_t on_command(const msg::Command& cmd, std::uint64_t now_ns, std::string& reason,
                          Outbox& out);

  Phase phase() const { return phase_; }
  // Actuator setpoints may be published at all (NaN or values).
  bool setpoints_allowed() const;
  // Stopped motors (NaN) may be sent to keep PX4's outputs fed: only to a disarmed PX4 in
  // offboard. PX4 takes actuator_motors from the bus in any mode, beside its own allocator's
  // (its offboard docs: do not publish them outside offboard), and a NaN stops a motor.
  bool stopped_setpoints_allowed() const;
  // The offboard_control_mode heartbeat is offered (see the phases above).
  bool offers_offboard() const;
  // Setpoints may carry thrust: PX4 says armed in offboard, and we are active or re-entering
  // a PX4 that was armed when the re-entry began.
  bool flying_allowed() const;
  bool px4_armed() const { return armed_; }
  std::uint8_t nav_state() const { return nav_state_; }
  bool px4_failsafe() const { return failsafe_; }
  bool link_ok(std::uint64_t now_ns) const;
  std::uint8_t hal_failsafe() const;  // omni::msg::FAILSAFE_*
  const std::string& refusal() const { return refusal_; }
  // Why CMD_ARM would be refused before anything goes to PX4 (refused for good, silent, still
  // connecting, no IMU, a heartbeat PX4 has not heard long enough), in that order; empty when
  // the graph may arm. hal_status's `ready`.
  std::string not_ready(std::uint64_t now_ns) const;
  double heartbeat_age_s(std::uint64_t now_ns) const;
  // Ticks that came late by stall_excused_from_ns or more, and how late they were in all.
  std::uint64_t stalls() const { return stalls_; }
  std::uint64_t stalled_ns() const { return stalled_ns_; }

 private:
  // kWarmUp: a re-entry waits, with nothing sent to PX4, for the heartbeat to have run.
  enum class Step : std::uint8_t { kWarmUp, kSetMode, kArm, kDisarm, kFallbackMode };
  struct Pending {
    msg::Command cmd;
    bool answer;  // a graph command waits for the final ack
    Step step;
    std::uint32_t px4_command;
    std::uint64_t sent_ns;
  };

  px4_msgs::msg::dds_::VehicleCommand_ make(std::uint32_t command, float p1, float p2 = 0.f,
                                            float p3 = 0.f) const;
  void send(const msg::Command& cmd, bool answer, Step step,
            px4_msgs::msg::dds_::VehicleCommand_ vc, std::uint64_t now_ns, Outbox& out);
  void finish(std::uint8_t result, const std::string& reason, Outbox& out);
  void enter_fallback(std::uint64_t now_ns, Outbox& out, const char* why);
  // Into taken_over, fallback or refused: the heartbeat stops, and its warm-up starts over.
  void stop_offering(Phase phase);
  // Ready, with PX4 armed in another mode (a pilot flying it): no heartbeat either.
  bool held_off() const;
  // The heartbeat is stopped (taken over, fallen back, held off): an arm re-enters, warm-up first.
  bool needs_reentry() const;
  // The graph's newest actuator_command is armed and within its deadline: it could fly PX4.
  bool graph_flies(std::uint64_t now_ns) const;
  // A start that failed returns to the phase it began in; `offboard_accepted`: PX4 accepted
  // DO_SET_MODE, so an armed PX4 is in offboard with nothing to fly it (then: the fallback).
  void abandon_start(std::uint64_t now_ns, Outbox& out, bool offboard_accepted);
  // Everything not_ready() says but the heartbeat's warm-up.
  std::string not_ready_but_warm_up(std::uint64_t now_ns) const;

  std::string responder_;
  Phase phase_ = Phase::kConnecting;
  Phase start_from_ = Phase::kReady;  // where the current start (arm or re-entry) began
  // A kill, a forced disarm or a disarm PX4 accepted: NaN motors even while PX4 still says armed,
  // until PX4 says disarmed.
  bool stopped_by_graph_ = false;
  // The current start began with PX4 armed (a re-entry in the air): the graph flies it as soon as
  // PX4 is in offboard, before the arm's formality is answered.
  bool airborne_start_ = false;
  bool graph_armed_ = false;  // the newest actuator_command's `armed`
  bool plausible_ = false;
  bool sensors_fresh_ = false;
  // A gap longer than the link's timeout restarts the order anyway (link_ok): the lead is no
  // tighter, so jitter around that timeout cannot refuse a good status.
  msg::StampOrder status_order_{/*equal_allowed=*/true, 2 * config.status_timeout_ns};
  std::string refusal_;
  std::optional<std::uint64_t> heartbeat_since_ns_;
  std::uint64_t last_heartbeat_ns_ = 0;
  std::uint64_t last_status_ns_ = 0;
  bool have_status_ = false;
  bool armed_ = false;
  bool failsafe_ = false;
  std::uint8_t nav_state_ = 0;
  // Seen since the last (re-)entry, so a status older than our command does
  // not read as a takeover.
  bool seen_offboard_ = false;
  bool seen_armed_ = false;
  hal_sim::CommandWatchdog watchdog_;
  std::optional<std::uint64_t> last_tick_ns_;
  std::uint64_t stalls_ = 0;
  std::uint64_t stalled_ns_ = 0;
  std::optional<Pending> pending_;
};

const char* to_string(OffboardLink::Phase phase);
const char* px4_result_name(std::uint8_t result);

}  // namespace omni::hal_px4

#endif
