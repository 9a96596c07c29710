#ifndef OMNI_LAUNCH_GRAPH_SPEC_HPP
#define OMNI_LAUNCH_GRAPH_SPEC_HPP

#include <map>
#include <string>
#include <vector>

namespace omni::launch {

enum class RestartPolicy { kNever, kOnFailure, kAlways };

const char* to_string(RestartPolicy policy);

// Backoff between restarts: the first comes after `initial_s`, each next one
// waits twice as long up to `max_s`; a run that lasted `reset_after_s` counts
// as stable and starts the doubling over.
struct Backoff {
  double initial_s = 0.5;
  double max_s = 10.0;
  double reset_after_s = 30.0;
};

struct ServiceSpec {
  std::string name;
  std::string binary;  // bare name (searched) or a path
  std::vector<std::string> args;
  std::map<std::string, std::string> env;
  std::vector<std::string> after;  // started once these are healthy
  RestartPolicy restart = RestartPolicy::kOnFailure;
  Backoff backoff;
  int max_restarts = -1;  // -1: no limit
  // An omnirotor service reports `health`; anything else (a DDS agent) is
  // taken as ready once it has run for `ready_after_s`.
  bool health = true;
  double ready_after_s = 0.5;
  double health_timeout_s = 20.0;
  double stop_timeout_s = 5.0;
  std::string dds;  // per-service backend, for mixed graphs; empty: the graph's
  // The CPUs the process may run on, ascending; empty: the launcher's own. The real-time
  // pipeline on one CPU wakes no idle CPU per hop (docs/PERFORMANCE.md, "pinned").
  std::vector<int> cpus;
};

struct GraphSpec {
  std::string name;
  std::string dds = "fastdds";
  int domain = 0;
  std::string qos_profile = "realtime";
  std::string log_level;  // empty: each service's own default
  std::map<std::string, std::string> env;
  std::vector<ServiceSpec> services;
};

}  // namespace omni::launch

#endif
