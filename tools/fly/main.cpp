// omni-fly: one scripted flight of the whole graph, recorded and scored.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "omni/fly/compare.hpp"
#include "omni/fly/fly_session.hpp"
#include "omni/fly/interrupt.hpp"
#include "omni/fly/plots.hpp"
#include "omni/model/vehicle.hpp"
#include "omni/msg/command.hpp"
#include "omni/runtime/common_flags.hpp"
#include "omni/runtime/data_path.hpp"

namespace {

// omni-launch: beside this binary when installed, in the build tree's tools/launch otherwise.
std::string find_launcher() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  for (const auto& candidate : {self.parent_path() / "omni-launch",
                                self.parent_path().parent_path() / "launch/omni-launch"}) {
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return OMNI_LAUNCH_BUILD_PATH;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace omni;
  CLI::App app("Flies a mission with the whole graph in simulation, records and scores it");
  fly::FlyOptions o;
  std::vector<std::string> swaps;
  bool plots = true;
  o.graph = runtime::data_path("graphs/sim.yaml");
  o.vehicle = runtime::data_path("vehicles/x500-gimbal.yaml");
  o.mission = runtime::data_path("missions/square.yaml");
  app.add_option("--graph", o.graph, "Graph file for omni-launch")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--vehicle", o.vehicle, "Vehicle file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--mission", o.mission, "Mission file")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--mode", o.mode, "Control mode")
      ->check(CLI::IsMember({"omni", "conventional"}))
      ->capture_default_str();
  app.add_option("--allocator", o.allocator, "Allocator")->capture_default_str();
  app.add_option("--scenario", o.scenario, "Scenario file for the simulated HAL")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", o.seed, "Seed of the simulation")->capture_default_str();
  app.add_option("--dds", o.dds,
                 "DDS backend of every process (default: the graph file's, service by service)")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}));
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_flag("--realtime", o.realtime, "HAL on the wall clock instead of lockstep");
  app.add_option("--step-timeout-ms", o.step_timeout_ms,
                 "Lockstep: how long hal-sim waits for a step's command before the step is missed")
      ->check(omni::runtime::finite_range(10.0, 60000.0))
      ->capture_default_str();
  app.add_option("--out", o.out, "Directory for the recording, report.json and plots")->required();
  app.add_option("--takeoff-m", o.takeoff_m, "Take-off height")
      ->check(omni::runtime::finite_range(0.3, 20.0))
      ->capture_default_str();
  app.add_option("--timeout-s", o.timeout_s, "Wall-clock limit of the whole flight")
      ->check(omni::runtime::finite_range(10.0, 7200.0))
      ->capture_default_str();
  app.add_option("--swap", swaps,
                 "Live allocator swap T:NAME, T seconds of sim time after the mission starts")
      ->each([&](const std::string& s) {
        const auto colon = s.find(':');
        if (colon == std::string::npos) throw CLI::ValidationError("--swap", "expected T:NAME");
        std::string t = s.substr(0, colon);
        // Sim time after the mission starts, within any mission omni-fly's timeout allows.
        if (const std::string why = omni::runtime::finite_range(0.0, 7200.0)(t); !why.empty()) {
          throw CLI::ValidationError("--swap", "T of " + s + ": " + why);
        }
        o.swaps.emplace_back(std::stod(t), s.substr(colon + 1));
      });
  app.add_option("--mark", o.marks,
                 "Report the worst tracking error in the 0.5 s from T s after the mission starts")
      ->check(omni::runtime::finite_range(0.0, 7200.0));
  app.add_option("--launcher", o.launcher, "omni-launch binary (default: found beside omni-fly)");
  app.add_option("--launch-arg", o.launch_args, "Extra argument for omni-launch (repeatable)");
  app.add_flag("!--no-csv", o.record_csv, "Do not record the topics to CSV (for benchmarks)");
  app.add_option("--hal", o.hal,
                 "The graph's HAL service (default: hal-px4 if the graph has one, else hal-sim)");
  app.add_flag("--attach", o.attach,
               "Fly the graph already running on --domain (started by hand or by a test) "
               "instead of launching --graph; give --hal if it is not hal-sim");
  app.add_flag("!--no-plots", plots, "Do not draw the PNG plots");
  std::vector<std::string> compare;
  app.add_option("--compare", compare,
                 "Instead of flying: overlay these flights' directories into --out and print "
                 "their reports side by side");
  CLI11_PARSE(app, argc, argv);
  if (!compare.empty()) return fly::compare_flights(compare, o.out);
  // A flight opens every CSV for writing before anything starts: into a directory that holds one
  // already, it would overwrite that recording, even if it then failed to launch.
  for (const char* kept : {"report.json", "launch.log", "ground_truth.csv"}) {
    std::error_code ec;
    const bool there = std::filesystem::exists(std::filesystem::path(o.out) / kept, ec);
    if (ec) {
      std::cerr << "omni-fly: --out " << o.out << ": " << ec.message() << "\n";
      return 2;
    }
    if (there) {
      std::cerr << "omni-fly: --out " << o.out << " already holds a flight (" << kept
                << "); fly into another directory, or remove that one first\n";
      return 2;
    }
  }
  if (o.launcher.empty()) o.launcher = find_launcher();
  for (std::string* p : {&o.graph, &o.vehicle, &o.mission, &o.scenario}) {
    if (!p->empty()) *p = std::filesystem::absolute(*p).string();
  }
  // The controller is sent the mission's path in a command's text; cut short, it would name
  // another file, found out only after the take-off.
  constexpr std::size_t kTextCapacity = decltype(msg::Command::text)::capacity();
  if (o.mission.size() > kTextCapacity) {
    std::cerr << "omni-fly: --mission: the absolute path " << o.mission << " is longer than the "
              << kTextCapacity
              << " characters a command carries; move the file or link it from a shorter path\n";
    return 2;
  }

  model::VehicleSpec vehicle;
  try {
    vehicle = model::load_vehicle_file(o.vehicle);
  } catch (const std::exception& e) {
    std::cerr << "omni-fly: " << e.what() << "\n";
    return 2;
  }
  fly::FlightRecord record;
  fly::FlyResult r;
  fly::install_interrupt_handlers();
  try {
    r = fly::fly(o, &record);
  } catch (const std::exception& e) {
    std::cerr << "omni-fly: " << e.what() << "\n";
    return 2;
  }
  {
    std::ofstream report(o.out + "/report.json");
    report << fly::report_json(o, r);
    report.close();
    if (!report) {
      std::cerr << "omni-fly: could not write " << o.out << "/report.json\n";
      return 2;
    }
  }
  if (plots) {
    const std::string title = o.mode + " / " + o.allocator;
    if (auto why = fly::plot_flight(record, vehicle, o.out, title); !why.empty()) {
      spdlog::warn("plots: {}", why);
    }
  }
  std::cout << fly::report_json(o, r);
  if (r.completed) return 0;
  std::cerr << "omni-fly: flight not completed: " << r.failure << "\n";
  if (const int signo = fly::interrupted()) return 128 + signo;
  return r.metrics.crashed ? 3 : 1;
}
