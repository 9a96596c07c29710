// omni-launch: starts a graph of services from a file, supervises it, and
// stops it in order.
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "omni/launch/binary_search.hpp"
#include "omni/launch/cpu_list.hpp"
#include "omni/launch/graph_file.hpp"
#include "omni/launch/overrides.hpp"
#include "omni/launch/restart_tracker.hpp"
#include "omni/launch/service_check.hpp"
#include "omni/launch/start_order.hpp"
#include "omni/launch/supervisor.hpp"
#include "omni/runtime/logging.hpp"
#include "omni/runtime/stop_deadline.hpp"

namespace {

// A service's own check loads a few files and exits: ten seconds is generous even on a loaded
// companion computer.
constexpr std::chrono::milliseconds kCheckTimeout{10000};

// --check: what would run, without starting anything.
void print_plan(const omni::launch::GraphSpec& g,
                const std::vector<omni::launch::ServiceBinary>& binaries) {
  using namespace omni::launch;
  std::ostringstream plan;
  plan << "graph " << g.name << " on " << g.dds << " domain " << g.domain << " (" << g.qos_profile
       << " QoS)\n";
  for (const auto i : start_order(g)) {
    const ServiceSpec& s = g.services[i];
    plan << "  " << s.name << ": "
         << (binaries[i].found() ? binaries[i].path : std::string("(not found) ") + s.binary);
    for (const auto& a : s.args) plan << ' ' << a;
    plan << "  [restart " << to_string(s.restart);
    if (!s.dds.empty()) plan << ", dds " << s.dds;
    if (!s.cpus.empty()) plan << ", cpus " << format_cpu_list(s.cpus);
    if (!s.after.empty()) {
      plan << ", after";
      for (const auto& d : s.after) plan << ' ' << d;
    }
    plan << "]\n";
  }
  std::cout << plan.str();
}

}  // namespace

static_assert(omni::launch::kStoppedLateExitCode == omni::runtime::StopDeadline::kExitCode,
              "the launcher reads the services' stop deadline by its exit code");

int main(int argc, char** argv) {
  using namespace omni::launch;
  CLI::App app(
      "Starts the services of a graph file in dependency order, waits for each to "
      "report healthy, restarts them by policy and stops them in reverse order",
      "omni-launch");
  std::string graph_file;
  Overrides o;
  LaunchOptions options;
  bool check = false;
  app.add_option("GRAPH", graph_file, "Graph file (deploy/graphs/*.yaml)")->required();
  app.add_option("--dds", o.dds,
                 "DDS backend for every process: fastdds or cyclonedds (env "
                 "OMNI_DDS, else the file's)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--domain", o.domain, "DDS domain id for every process (env OMNI_DOMAIN)")
      ->check(CLI::Range(0, 232));
  app.add_option("--qos-profile", o.qos_profile,
                 "realtime or lockstep, for every process (env OMNI_QOS_PROFILE)")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--log-level", o.log_level, "Log level of omni-launch and every process")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.add_option("--bin-dir", options.bin_dirs,
                 "Directory searched first for the graph's binaries (repeatable; then "
                 "OMNI_BIN_PATH, omni-launch's own directory, its build tree, PATH)");
  app.add_option("--arg", o.extra_args,
                 "SERVICE=ARG: append ARG to SERVICE's arguments "
                 "(repeatable)");
  app.add_option("--cpus", o.cpus,
                 "CPU list for every service, e.g. 1 or 2-3, replacing the file's `cpus` "
                 "(the real-time pipeline on one CPU: docs/companion.md)");
  app.add_option("--ready-file", options.ready_file,
                 "Write 'NAME PID' lines here once the graph is up (and after each restart)");
  app.add_flag("--check", check,
               "Check the graph file, the binaries and each service's flags and files (its own "
               "--check), print the plan, exit");
  app.footer(
      "Exit status: 0 stopped by SIGINT/SIGTERM, 1 bring-up failed, 2 bad graph file, "
      "flag or binary, 3 every service ended and some failed.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadGraph;  // as the footer says, not CLI11's codes
  }
  try {
    omni::runtime::init_logging("launch", o.log_level);
  } catch (const std::exception& e) {
    std::cerr << "omni-launch: " << e.what() << "\n";
    return kExitBadGraph;
  }
  GraphSpec graph;
  try {
    graph = load_graph_file(graph_file);
    apply_overrides(graph, o, process_env());
    check_cpus(graph, allowed_cpus());
    if (check) {
      const auto binaries = find_service_binaries(graph, search_dirs(options.bin_dirs));
      print_plan(graph, binaries);
      int failed = 0;
      for (const ServiceCheck& c : check_services(graph, binaries, kCheckTimeout)) {
        if (!c.supported) {
          std::cout << "  " << c.service << ": no --check, not run\n";
        } else if (c.passed) {
          std::cout << "  " << c.service << ": check passed\n";
        } else {
          ++failed;
          std::cerr << "omni-launch: " << c.service << " fails its check:\n" << c.output;
        }
      }
      return failed == 0 ? 0 : kExitBadGraph;
    }
  } catch (const std::exception& e) {
    std::cerr << "omni-launch: " << e.what() << "\n";
    return kExitBadGraph;
  }
  std::unique_ptr<Supervisor> supervisor;
  try {
    supervisor = std::make_unique<Supervisor>(std::move(graph), options);
  } catch (const std::exception& e) {
    std::cerr << "omni-launch: " << e.what() << "\n";
    return kExitBadGraph;
  }
  try {
    return supervisor->run();
  } catch (const std::exception& e) {
    std::cerr << "omni-launch: " << e.what() << "\n";
    return kExitBringUpFailed;  // the destructor still kills every child
  }
}
