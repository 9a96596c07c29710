// omni-controller: flight modes, missions and cascaded control -> wrench_setpoint.
#include <filesystem>
#include <optional>

#include "omni/bus/topics.hpp"
#include "omni/controller/controller.hpp"
#include "omni/controller/lockstep_gate.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/schema.hpp"
#include "omni/runtime/clock_id.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/command_intake.hpp"
#include "omni/runtime/data_path.hpp"
#include "omni/runtime/logging.hpp"
#include "omni/runtime/monotonic_clock.hpp"
#include "omni/runtime/service_main.hpp"
#include "omni/runtime/source_log.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  runtime::ServiceMain svc("controller", "Cascaded position/attitude control to a body wrench");
  const std::string& vehicle_file = svc.add_vehicle_flag();
  std::string config_file;
  svc.app().add_option("--config", config_file,
                       "Controller gains/limits file (default: deploy/controllers/<vehicle "
                       "name>.yaml, else built-in PX4 defaults)");
  if (auto rc = svc.parse(argc, argv)) return *rc;

  const auto vehicle = svc.load([&] { return model::load_vehicle_file(vehicle_file); });
  if (!vehicle) return runtime::ServiceMain::kBadConfig;
  const auto config = svc.load([&] {
    std::string path = config_file;
    if (path.empty()) {
      path = runtime::data_path("controllers/" + vehicle->name + ".yaml");
      if (!std::filesystem::exists(path)) {
        spdlog::warn("no {}: using the built-in PX4 defaults", path);
        return controller::ControllerConfig{};
      }
    }
    spdlog::info("controller file {}", path);
    return controller::load_controller_config(path);
  });
  if (!config) return runtime::ServiceMain::kBadConfig;
  if (svc.checking()) return svc.checked();

  const bool lockstep = svc.node_options().profile == bus::QosProfile::kLockstep;
  controller::Controller ctl(*vehicle, *config, msg::schema_hash(), runtime::fresh_clock_id(),
                             lockstep);
  const double envelope = ctl.cascade().limits().level_lateral_accel_m_s2;
  if (config->omni_accel_xy_max_m_s2 > envelope) {
    spdlog::warn(
        "acceleration.omni_xy_max_m_s2 {} exceeds the level envelope {:.2f} m/s^2 of {}: "
        "capped to it",
        config->omni_accel_xy_max_m_s2, envelope, vehicle->name);
  }
  auto& node = svc.node();
  controller::LockstepGate gate(lockstep);
  auto wrench_pub = node.publish(bus::topics::wrench_setpoint);
  auto reference_pub = node.publish(bus::topics::trajectory_reference);
  auto status_pub = node.publish(bus::topics::controller_status);
  auto ack_pub = node.publish(bus::topics::command_ack);
  runtime::RateLimitedLog bad_input_log;
  std::uint64_t rejected_seen = 0;
  std::string shown = ctl.describe();
  svc.health().set_state(msg::SERVICE_OK, shown);

  const auto after_input = [&] {
    if (ctl.rejected_inputs() != rejected_seen) {
      svc.health().count_rejected(ctl.rejected_inputs() - rejected_seen);
      rejected_seen = ctl.rejected_inputs();
      bad_input_log.warn("rejected {}: {}", ctl.last_rejected_input(), ctl.last_rejection());
    }
    if (ctl.describe() != shown) {
      shown = ctl.describe();
      svc.health().set_state(msg::SERVICE_OK, shown);
    }
  };
  msg::WrenchSetpoint last_wrench{};
  bool sent_a_wrench = false;
  const auto drain = [&] {
    const msg::AllocatorStatus* paired = nullptr;
    while (const msg::VehicleState* s = gate.next(paired)) {
      const std::uint64_t t0 = runtime::monotonic_ns();
      const auto& out = ctl.on_state(*s, paired);
      // In lockstep the status goes before the step's answer: once the step is answered, what
      // it changed (a flight mode, a finished mission) is on the wire too, for a script that
      // decides at a pause on what it has heard. In real time the wrench is the latency path.
      if (!out.answer) {
        sent_a_wrench = false;  // nor is a step said again answered
        after_input();
        bad_input_log.warn(
            "{} vehicle_states in a row rejected while armed: no wrench until a "
            "good one, the HAL's failsafe lands",
            controller::Controller::kHoldRejectedStates);
        continue;
      }
      if (out.status_due && lockstep) status_pub.write(out.status);
      wrench_pub.write(out.wrench);
      last_wrench = out.wrench;
      sent_a_wrench = true;
      gate.sent(out.wrench.hdr.origin_ns);
      if (out.has_reference) reference_pub.write(out.reference);
      if (out.status_due && !lockstep) status_pub.write(out.status);
      // Compute time of the update: the stamps may be sim time (lockstep).
      svc.health().record_latency_ns(runtime::monotonic_ns() - t0);
      svc.health().count_loop();
      after_input();
    }
  };
  runtime::SourceLog sources("estimator", bus::topics::vehicle_state.name);
  node.subscribe(bus::topics::vehicle_state, [&](const msg::VehicleState& s) {
    const bool followed = ctl.follows(s);
    sources.update(ctl.followed_estimator(), ctl.refused_estimator());
    if (!followed) {
      const auto& out = ctl.on_other_source(s);
      if (out.answer) {
        // The wrench in force for the gate too: the next state pairs with its status.
        wrench_pub.write(out.wrench);
        last_wrench = out.wrench;
        sent_a_wrench = true;
        gate.sent(out.wrench.hdr.origin_ns);
      }
      after_input();
      return;
    }
    switch (gate.push(s)) {
      case controller::LockstepGate::Arrival::kRepeatRun:
      case controller::LockstepGate::Arrival::kRepeatQueued:
        // The HAL said an unanswered step again. Run, the state's wrench may have been lost on
        // the way: the allocator answers it again. Still queued, the state waits for the
        // allocator_status of the step before, which may have been lost (both are read best
        // effort, bus::qos::kLockstepChain): the wrench before, said again, makes the
        // allocator say that status again.
        if (sent_a_wrench) wrench_pub.write(last_wrench);
        return;
      case controller::LockstepGate::Arrival::kDroppedOldest:
        bad_input_log.warn("lockstep queue full: oldest state dropped");
        break;
      case controller::LockstepGate::Arrival::kQueued:
        break;
    }
    drain();
  });
  node.subscribe(bus::topics::allocator_status, [&](const msg::AllocatorStatus& a) {
    if (ctl.check_allocator(a)) {
      gate.on_allocator_status(a);
    } else {
      gate.on_refused_allocator_status(a.hdr.origin_ns);
    }
    after_input();
    drain();
  });
  node.subscribe(bus::topics::hal_status, [&](const msg::HalStatus& h) {
    ctl.on_hal_status(h);
    // Said at once: with the estimator gone there may be no state to carry it.
    if (ctl.status_dirty()) status_pub.write(ctl.publish_status());
    after_input();
  });
  node.subscribe(bus::topics::health, [&](const msg::Health& h) { ctl.on_health(h); });
  node.subscribe(bus::topics::trajectory_setpoint, [&](const msg::TrajectorySetpoint& sp) {
    ctl.on_trajectory_setpoint(sp);
    after_input();
  });
  runtime::RateLimitedLog refusal_log;
  runtime::CommandIntake commands(svc.name(), &svc.health());
  node.subscribe(bus::topics::command, [&](const msg::Command& cmd) {
    const auto send = [&](const msg::CommandAck& a) { ack_pub.write(a); };
    // A repeat gets the same answer again, not a second action; refused at the door, a command
    // was logged there and changed nothing.
    if (commands.repeats(cmd, send) || commands.refuses(cmd, send)) return;
    const auto judge = [&](const msg::Command& c, const char*& r) { return ctl.judge(c, r); };
    const std::uint64_t rejected_before = ctl.rejected_inputs();
    const auto ack = runtime::answer_command(cmd, svc.name(), judge);
    // Likewise what a command changed goes out before its ack.
    if (ctl.status_dirty()) status_pub.write(ctl.publish_status());
    // A bad request is counted and logged as a rejected input (after_input), not again here.
    const bool bad_request = ctl.rejected_inputs() != rejected_before;
    if (ack) {
      ack_pub.write(*ack);
      commands.remember(*ack);
      // The ack carries the reason to the sender; the log keeps it for the flight's record, at
      // a bounded rate, so a sender that repeats a refused command cannot flood it.
      if (ack->result == msg::ACK_REJECTED && !bad_request) {
        refusal_log.warn("command (kind {}) refused in {}: {}", cmd.kind, ctl.describe(),
                         ack->reason.view());
      }
    }
    after_input();
  });
  status_pub.write(ctl.publish_status());
  return svc.spin();
}
