#ifndef OMNI_FLY_FLY_SESSION_HPP
#define OMNI_FLY_FLY_SESSION_HPP

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "omni/fly/flight_metrics.hpp"

namespace omni::fly {

struct FlyOptions {
  std::string graph;
  std::string vehicle;
  std::string mission;
  std::string mode = "omni";  // omni | conventional
  std::string allocator = "pseudo_inverse";
  std::string scenario;  // empty: the calm default
  std::uint64_t seed = 1;
  // Every process's backend; empty: the graph file's (or OMNI_DDS), as omni-launch reads it.
  std::string dds;
  int domain = 0;
  bool realtime = false;  // the HAL on the wall clock instead of lockstep
  // Lockstep: how long the physics (hal-sim or the PX4 emulator) waits for a step's command before
  // it counts the step missed. Longer than the HAL's own 200 ms: a flight is a measurement, and on
  // a loaded machine (CI on 2 cores beside other graphs) one stalled process must not change the
  // flight.
  double step_timeout_ms = 2000.0;
  std::string out;
  double takeoff_m = 1.5;
  double timeout_s = 600.0;  // wall clock, the whole flight
  // Live allocator swaps: (seconds of sim time after the mission's start, allocator name).
  std::vector<std::pair<double, std::string>> swaps;
  // Windows of 0.5 s (seconds after the mission's start) whose worst tracking error is reported,
  // to compare a flight without swaps against one with them. Each swap adds its own.
  std::vector<double> marks;
  std::string launcher;                  // omni-launch to run the graph with
  std::vector<std::string> launch_args;  // passed to it as they are
  bool record_csv = true;
  // The HAL service (health, arm ack) and the simulated vehicle's (lockstep, seed, scenario
  // flags); empty: from the graph file (hal-sim for both, or hal-px4 + px4-emulator).
  std::string hal;
  std::string physics;
  // Fly a graph that is already running on `domain` instead of launching `graph`.
  bool attach = false;
};

struct FlyResult {
  bool completed = false;
  // The backend the graph ran on ("mixed" when its services differ), and each service's.
  std::string dds;
  std::vector<std::pair<std::string, std::string>> dds_by_service;
  std::string failure;  // why not, for the report and the exit status
  FlightMetrics metrics;
  double sim_time_s = 0.0;   // from the arm to the flight's end
  double wall_time_s = 0.0;  // the whole run, graph start and stop included
  // The wall time of sim_time_s's own span, over which realtime_factor is taken: the graph's
  // start-up and stop are no part of how fast it flies.
  double flight_wall_time_s = 0.0;
  std::uint64_t missed_steps = 0;
  // Samples heard again because the HAL said an unanswered step again (repeat_filter.hpp): kept
  // out of the recording and the metrics, and a count of losses on the pipeline's hops.
  std::uint64_t repeated_samples = 0;
  std::uint64_t rejected_inputs = 0;
  // The same by service, in name order: which stage refused what, from its health.
  std::vector<std::pair<std::string, std::uint64_t>> rejected_by_service;
  std::vector<std::string> swap_results;  // one line per swap: "t name: result reason"
  double mission_start_s = 0.0;           // sim time
  double mission_end_s = 0.0;
};

// Runs the whole scripted flight: graph up, mode and allocator set, arm, takeoff, mission,
// land, graph down; records every topic to DIR/*.csv and scores the flight.
// `keep`, when given, receives the in-memory recording (for plots).
FlyResult fly(const FlyOptions& options, FlightRecord* keep = nullptr);

// `v` as a JSON string, quoted and escaped; bytes that are no UTF-8 become U+FFFD.
std::string json_string(const std::string& v);

// report.json: the keys the integration tests and users rely on (issue 7).
std::string report_json(const FlyOptions& options, const FlyResult& result);

}  // namespace omni::fly

#endif
