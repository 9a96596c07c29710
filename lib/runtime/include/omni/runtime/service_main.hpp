#ifndef OMNI_RUNTIME_SERVICE_MAIN_HPP
#define OMNI_RUNTIME_SERVICE_MAIN_HPP

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "omni/bus/node.hpp"
#include "omni/runtime/common_flags.hpp"
#include "omni/runtime/health_reporter.hpp"
#include "omni/runtime/stop_deadline.hpp"

namespace omni::runtime {

// The start-up and shut-down every service shares, so each main.cpp only
// adds its own flags and wires its library:
//   ServiceMain svc("allocator", "...");
//   svc.app().add_option(...);
//   if (auto rc = svc.parse(argc, argv)) return *rc;
//   MyService s(svc.node(), svc.health());
//   return svc.spin();
class ServiceMain {
 public:
  ServiceMain(std::string name, std::string description);
  // Begins the stop if spin() did not (a main that returns after parse()): what is left of
  // the process, the node's teardown and exit(), is bounded by the stop budget.
  ~ServiceMain();

  CLI::App& app() { return app_; }
  // Adds --vehicle, defaulting to the X500-gimbal file; read it after parse().
  const std::string& add_vehicle_flag();
  // Parses flags, sets up logging, signal handling, the node and health.
  // Returns the exit code when the process should end now (--help, a bad
  // flag or environment value, DDS failing to start), else nullopt.
  // With --check nothing of the bus is started: the main loads what it
  // loads, then returns checked() before it touches node() or health().
  std::optional<int> parse(int argc, char** argv);

  // --check: the flags, the environment and the files the main loads are
  // judged, and the process exits without joining the bus (omni-launch
  // --check runs every service so before a flight).
  bool checking() const { return check_only_; }
  // Says the check passed and returns the exit code for main.
  int checked() const;
  // What the node is, or would be, started with; valid after parse().
  const bus::NodeOptions& node_options() const { return node_options_; }

  bus::Node& node() { return *node_; }
  HealthReporter& health() { return *health_; }
  const std::string& name() const { return name_; }

  // Runs a start-up step that may throw (loading a vehicle or config file);
  // on failure prints "omni-<name>: <reason>" and returns nullopt, and the
  // main returns kBadConfig.
  template <class F>
  auto load(F&& step) -> std::optional<decltype(step())> {
    try {
      return step();
    } catch (const std::exception& e) {
      report_error(e.what());
      return std::nullopt;
    }
  }
  static constexpr int kBadConfig = 2;

  // Spins until SIGINT/SIGTERM, then reports STOPPING. Returns the exit code. From the signal
  // on, the process has its stop budget (stop_budget_from_env(), StopDeadline) to end; past it, it
  // says where it was stuck and exits with StopDeadline::kExitCode (kOwnStopExitCode for a stop
  // it began itself, after an unhandled error).
  int spin();

 private:
  void report_error(const char* what) const;

  std::string name_;
  CLI::App app_;
  CommonFlags flags_;
  bool check_only_ = false;
  bus::NodeOptions node_options_;
  std::string vehicle_file_;
  // Before the node, so that it outlives, and bounds, the node's teardown.
  std::unique_ptr<StopDeadline> stop_deadline_;
  std::unique_ptr<bus::Node> node_;
  std::unique_ptr<HealthReporter> health_;
};

}  // namespace omni::runtime

#endif
