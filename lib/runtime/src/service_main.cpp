#include "omni/runtime/service_main.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <exception>
#include <iostream>

#include "omni/bus/signals.hpp"
#include "omni/msg/health.hpp"
#include "omni/msg/schema.hpp"
#include "omni/msg/service_names.hpp"
#include "omni/runtime/data_path.hpp"
#include "omni/runtime/logging.hpp"

namespace omni::runtime {

ServiceMain::ServiceMain(std::string name, std::string description)
    : name_(std::move(name)), app_(std::move(description), "omni-" + name_) {
  add_common_flags(app_, flags_);
  auto* name_flag =
      app_.add_option("--name", name_, "Service name in health (default: " + name_ + ")");
  // omnictl knows a HAL's answers by the prefix (it re-sends an arm until a HAL has it, then takes
  // back an arm no HAL answered): a HAL named otherwise had its accepted arm taken back.
  if (name_.starts_with(msg::kHalNamePrefix)) {
    name_flag->check([](const std::string& v) { return msg::hal_name_problem(v); });
  }
  app_.add_flag("--check", check_only_,
                "Check the flags, the environment and the files, then exit (0: they would "
                "start) without joining the bus");
}

ServiceMain::~ServiceMain() {
  if (!stop_deadline_) return;
  stop_deadline_->begin();
  stop_deadline_->phase("tearing down the node");
}

const std::string& ServiceMain::add_vehicle_flag() {
  vehicle_file_ = data_path("vehicles/x500-gimbal.yaml");
  app_.add_option("--vehicle", vehicle_file_, "Vehicle file")->capture_default_str();
  return vehicle_file_;
}

std::optional<int> ServiceMain::parse(int argc, char** argv) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105, 106, ...) would tell a supervisor nothing; a bad flag is a bad
    // configuration like a bad file.
    return app_.exit(e) == 0 ? 0 : kBadConfig;
  }
  try {
    init_logging(name_, flags_.log_level);
    node_options_ = resolve_node_options(flags_);
    if (check_only_) return std::nullopt;
    const bus::NodeOptions& options = node_options_;
    bus::install_shutdown_handlers();
    std::chrono::milliseconds budget;
    try {
      budget = stop_budget_from_env(std::getenv("OMNI_STOP_TIMEOUT_S"));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    stop_deadline_ = std::make_unique<StopDeadline>("omni-" + name_, budget, bus::shutdown_fd());
    node_ = std::make_unique<bus::Node>(name_, options);
    health_ = std::make_unique<HealthReporter>(*node_, name_);
    spdlog::info("pid {} on {} domain {} ({} QoS), schema {}", ::getpid(),
                 bus::to_string(options.backend), options.domain, bus::to_string(options.profile),
                 msg::schema_hash());
  } catch (const CLI::Error& e) {
    report_error(e.what());
    return kBadConfig;
  } catch (const std::exception& e) {
    report_error(e.what());
    return 1;
  }
  return std::nullopt;
}

int ServiceMain::checked() const {
  std::cout << "omni-" << name_ << ": check passed (" << bus::to_string(node_options_.backend)
            << " domain " << node_options_.domain << ", " << bus::to_string(node_options_.profile)
            << " QoS)\n";
  return 0;
}

void ServiceMain::report_error(const char* what) const {
  std::cerr << "omni-" << name_ << ": " << what << "\n";
}

int ServiceMain::spin() {
  stop_deadline_->phase("in a callback or the spin loop");
  try {
    node_->spin();
  } catch (const std::exception& e) {
    stop_deadline_->begin();
    stop_deadline_->phase("tearing down the service and its node after an error");
    spdlog::critical("stopping on an unhandled error: {}", e.what());
    health_->set_error(e.what());
    health_->set_state(msg::SERVICE_ERROR);
    return 1;
  }
  stop_deadline_->begin();  // a spin may also end without a signal
  stop_deadline_->phase("tearing down the service and its node");
  health_->set_state(msg::SERVICE_STOPPING);
  spdlog::info("stopped");
  return 0;
}

}  // namespace omni::runtime
