// omni-hal-px4: the real vehicle's HAL, over PX4's uXRCE-DDS bridge (docs/px4.md).
#include <spdlog/spdlog.h>

#include "omni/estimator/estimator_config_file.hpp"
#include "omni/hal_px4/hal_px4_service.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/runtime/clock_id.hpp"
#include "omni/runtime/service_main.hpp"

int main(int argc, char** argv) {
  using namespace omni;
  runtime::ServiceMain svc("hal-px4", "PX4 (Pixhawk) HAL over the uXRCE-DDS bridge");
  const std::string& vehicle_file = svc.add_vehicle_flag();
  hal_px4::HalPx4Options options;
  double heartbeat_hz = 20.0;
  double deadline_ms = 50.0;
  std::string fallback = "land";
  int target_system = 1;
  svc.app()
      .add_option("--px4-namespace", options.px4_namespace,
                  "Namespace of PX4's bridge topics: rt/<ns>/fmu/... (empty: rt/fmu/...)")
      ->capture_default_str();
  svc.app()
      .add_option("--heartbeat-hz", heartbeat_hz, "OffboardControlMode rate; PX4 needs >= 2 Hz")
      ->check(omni::runtime::finite_range(10.0, 200.0))
      ->capture_default_str();
  svc.app()
      .add_option("--command-deadline-ms", deadline_ms,
                  "actuator_command older than this in flight starts the fallback")
      ->check(omni::runtime::finite_range(5.0, 1000.0))
      ->capture_default_str();
  svc.app()
      .add_option("--stale-fallback", fallback, "What PX4 is told to do then: land or hold")
      ->check(CLI::IsMember({"land", "hold"}))
      ->capture_default_str();
  svc.app()
      .add_option("--target-system", target_system, "PX4's MAV_SYS_ID")
      ->check(CLI::Range(1, 255))
      ->capture_default_str();
  std::string estimator_config;
  svc.app().add_option("--estimator-config", estimator_config,
                       "The estimator's --config: its limits and status.max_pose_lead_s bound the "
                       "mocap poses forwarded to PX4 (the estimator's defaults without)");
  svc.app().add_flag("--no-mocap-forward{false}", options.forward_mocap,
                     "Do not forward mocap_pose to fmu/in/vehicle_visual_odometry");
  auto* mode = svc.app().add_option_group("stepping", "How time runs");
  mode->add_flag("--lockstep", options.lockstep,
                 "Against omni-px4-emulator --lockstep only: PX4 time is the graph clock and "
                 "every rule runs in data time (needs --qos-profile lockstep)");
  mode->add_flag("--realtime{false}", options.lockstep, "PX4 time by time sync (the default)");
  if (auto rc = svc.parse(argc, argv)) return *rc;
  if (options.lockstep && svc.node_options().profile != bus::QosProfile::kLockstep) {
    spdlog::error("--lockstep needs --qos-profile lockstep: a best-effort stream may drop a step");
    return runtime::ServiceMain::kBadConfig;
  }

  const auto vehicle = svc.load([&] { return model::load_vehicle_file(vehicle_file); });
  if (!vehicle) return runtime::ServiceMain::kBadConfig;
  if (!estimator_config.empty()) {
    const auto config =
        svc.load([&] { return estimator::load_estimator_config(estimator_config); });
    if (!config) return runtime::ServiceMain::kBadConfig;
    options.mocap_limits = config->limits.pose;
    options.max_pose_lead_ns = config->max_pose_lead_ns;
  }
  options.name = svc.name();
  options.clock_id = runtime::fresh_clock_id();
  options.link.heartbeat_period_ns = static_cast<std::uint64_t>(1e9 / heartbeat_hz);
  options.link.command_deadline_ns = static_cast<std::uint64_t>(deadline_ms * 1e6);
  options.link.fallback =
      fallback == "hold" ? hal_px4::StaleFallback::kHold : hal_px4::StaleFallback::kLand;
  options.link.target_system = static_cast<std::uint8_t>(target_system);
  // The link itself is built on the node, so a check ends with the flags and the vehicle.
  if (svc.checking()) return svc.checked();
  const auto service = svc.load([&] {
    return std::make_unique<hal_px4::HalPx4Service>(svc.node(), svc.health(), *vehicle, options);
  });
  if (!service) return runtime::ServiceMain::kBadConfig;
  spdlog::info("PX4 bridge topics under rt/{}fmu/, {} rotors, heartbeat {} Hz, deadline {} ms{}",
               options.px4_namespace.empty() ? "" : options.px4_namespace + "/",
               vehicle->rotors.size(), heartbeat_hz, deadline_ms,
               options.lockstep ? ", lockstep" : "");
  return svc.spin();
}
