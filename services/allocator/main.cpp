// omni-allocator: wrench_setpoint -> rotor thrusts and tilts, with live allocator swaps.
#include <spdlog/spdlog.h>

#include <optional>
#include <string>

#include "omni/allocator/allocator_config.hpp"
#include "omni/allocator/allocator_pipeline.hpp"
#include "omni/allocator/allocator_registry.hpp"
#include "omni/bus/topics.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/runtime/command_ack.hpp"
#include "omni/runtime/command_intake.hpp"
#include "omni/runtime/logging.hpp"
#include "omni/runtime/service_main.hpp"
#include "omni/runtime/source_log.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  runtime::ServiceMain svc("allocator", "Turns the body wrench into rotor thrusts and tilt angles");
  const std::string& vehicle_file = svc.add_vehicle_flag();
  std::string config_file;
  std::string allocator_flag;
  svc.app().add_option(
      "--config", config_file,
      "Allocator config file (allocator, blend_window_s), e.g. deploy/allocator.yaml");
  svc.app().add_option(
      "--allocator", allocator_flag,
      "Start-up allocator, overriding the config: " + allocator::known_allocators());
  if (auto rc = svc.parse(argc, argv)) return *rc;

  const auto loaded_vehicle = svc.load([&] { return model::load_vehicle_file(vehicle_file); });
  if (!loaded_vehicle) return runtime::ServiceMain::kBadConfig;
  const auto pipeline_ptr = svc.load([&] {
    allocator::PipelineOptions options;
    if (!config_file.empty()) options = allocator::load_allocator_config(config_file);
    options.lockstep = svc.node_options().profile == bus::QosProfile::kLockstep;
    if (!allocator_flag.empty()) {
      try {
        options.allocator = allocator_flag;
        return std::make_shared<allocator::AllocatorPipeline>(*loaded_vehicle, options);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--allocator: ") + e.what());
      }
    }
    return std::make_shared<allocator::AllocatorPipeline>(*loaded_vehicle, options);
  });
  if (!pipeline_ptr) return runtime::ServiceMain::kBadConfig;
  if (svc.checking()) return svc.checked();
  allocator::AllocatorPipeline& pipeline = **pipeline_ptr;

  auto cmd_pub = svc.node().publish(bus::topics::actuator_command);
  auto status_pub = svc.node().publish(bus::topics::allocator_status);
  auto ack_pub = svc.node().publish(bus::topics::command_ack);
  runtime::RateLimitedLog reject_log;
  runtime::RateLimitedLog fallback_log;
  runtime::RateLimitedLog fault_log;
  runtime::RateLimitedLog refusal_log;
  bool faulted = false;
  runtime::SourceLog sources("controller", bus::topics::wrench_setpoint.name);
  svc.node().subscribe(bus::topics::wrench_setpoint, [&](const msg::WrenchSetpoint& w) {
    const auto& out = pipeline.on_wrench(w);
    sources.update(pipeline.followed_source(), pipeline.refused_source());
    if (out.answer) {
      cmd_pub.write(out.command);
      status_pub.write(out.status);
    }
    if (out.repeat) return;
    if (!out.other_source) svc.health().count_loop();
    if (out.rejected_because) {
      svc.health().count_rejected();
      reject_log.warn("rejected wrench_setpoint seq {}: {}{}", w.hdr.seq, out.rejected_because,
                      out.answer || out.other_source
                          ? ""
                          : " (too many in a row while armed: not answered, so the HAL's "
                            "failsafe lands)");
    } else {
      svc.health().record_latency_ns(out.status.solve_time_ns);
    }
    if (out.faulty_answer) {
      fault_log.warn("wrench_setpoint seq {}: {}", w.hdr.seq, out.faulty_answer);
      svc.health().set_state(msg::SERVICE_DEGRADED, out.faulty_answer);
      svc.health().set_error(out.faulty_answer);
      faulted = true;
    } else if (faulted && !out.other_source && !out.command.armed) {
      // Down and disarmed, the next flight starts on an allocator that has not failed it.
      faulted = false;
      spdlog::info("disarmed after an allocator fault; allocator {}", pipeline.active_allocator());
      svc.health().set_state(msg::SERVICE_OK,
                             std::string("allocator ") + std::string(pipeline.active_allocator()));
    }
    if (out.fell_back_because) {
      fallback_log.warn("control mode {} on the wire: {}; now {}", w.control_mode,
                        out.fell_back_because, pipeline.active_allocator());
    }
  });
  runtime::CommandIntake commands(svc.name(), &svc.health());
  svc.node().subscribe(bus::topics::command, [&](const msg::Command& cmd) {
    const auto send = [&](const msg::CommandAck& a) { ack_pub.write(a); };
    // A repeat gets its answer again, not a second swap; refused at the door, a command was
    // logged there, and may not be a swap at all.
    if (commands.repeats(cmd, send) || commands.refuses(cmd, send)) return;
    bool bad_request = false;
    const auto ack = runtime::answer_command(
        cmd, svc.name(), [&](const msg::Command& c, const char*& reason) -> std::uint8_t {
          if (c.kind != msg::CMD_SET_ALLOCATOR) return msg::ACK_UNSUPPORTED;
          const std::uint8_t result = pipeline.request_swap(c.text.view(), reason);
          bad_request = !pipeline.has_allocator(c.text.view());
          if (bad_request) commands.count_bad_request(c, reason);
          return result;
        });
    if (!ack) return;
    ack_pub.write(*ack);
    commands.remember(*ack);
    // A sender that repeats a refused swap gets its answer every time, the log at a bounded rate.
    if (ack->result == msg::ACK_ACCEPTED) {
      spdlog::info("set allocator '{}': accepted ({})", cmd.text.view(), ack->reason.view());
    } else if (!bad_request) {  // logged where it was counted
      refusal_log.warn("set allocator '{}': refused ({})", cmd.text.view(), ack->reason.view());
    }
  });
  spdlog::info("allocator {} for {} rotors of {}", pipeline.active_allocator(),
               loaded_vehicle->rotors.size(), loaded_vehicle->name);
  svc.health().set_state(msg::SERVICE_OK,
                         std::string("allocator ") + std::string(pipeline.active_allocator()));
  return svc.spin();
}
