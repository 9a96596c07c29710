#ifndef OMNI_LAUNCH_SUPERVISOR_HPP
#define OMNI_LAUNCH_SUPERVISOR_HPP

#include <sys/types.h>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "omni/launch/graph_spec.hpp"
#include "omni/launch/health_watch.hpp"
#include "omni/launch/line_prefixer.hpp"
#include "omni/launch/restart_tracker.hpp"

namespace omni::launch {

struct LaunchOptions {
  std::vector<std::string> bin_dirs;
  // Written (atomically) once every service is up, and rewritten on each
  // restart: one "NAME PID" line per running service.
  std::string ready_file;
};

// Exit codes of omni-launch, for scripts and the tools that run it.
inline constexpr int kExitStopped = 0;         // stopped by SIGINT/SIGTERM, or all ended cleanly
inline constexpr int kExitBringUpFailed = 1;   // a service failed to start or to report healthy
inline constexpr int kExitBadGraph = 2;        // bad graph file, flag, or binary not found
inline constexpr int kExitServicesFailed = 3;  // every service ended, some failing

// Runs a graph: starts services in dependency order, each once those it
// comes after are healthy; prefixes their output; restarts them by policy;
// and stops them in reverse order on SIGINT/SIGTERM (a second signal kills
// at once). Construct it from the main thread before any other thread
// exists: it blocks the signals it handles for the whole process.
class Supervisor {
 public:
  Supervisor(GraphSpec graph, LaunchOptions options);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  int run();

 private:
  using Clock = std::chrono::steady_clock;
  enum class State { kWaiting, kStarting, kUp, kBackoff, kDown, kStopped };
  struct Service {
    const ServiceSpec* spec = nullptr;
    std::string path;
    State state = State::kWaiting;
    pid_t pid = -1;
    int fd = -1;
    std::unique_ptr<LinePrefixer> prefixer;
    RestartTracker tracker;
    Clock::time_point started{};
    Clock::time_point restart_at{};
    bool ever_healthy = false;
    bool warned_slow = false;
    bool last_failed = false;
  };

  void pump(std::chrono::milliseconds timeout);
  void read_output(Service& s, bool until_eof);
  void reap();
  void on_exit(Service& s, ExitStatus status);
  void step(Service& s);
  void start(Service& s);
  void stop_all();
  void kill_all();
  void write_ready_file() const;
  bool deps_up(const Service& s) const;
  std::map<std::string, std::string> environment_for(const Service& s) const;
  void emit(const std::string& text) const;

  GraphSpec graph_;
  LaunchOptions options_;
  std::vector<Service> services_;
  std::vector<std::size_t> order_;
  std::map<std::string, std::size_t> by_name_;
  int signal_fd_ = -1;
  std::unique_ptr<HealthWatch> health_;
  bool stop_requested_ = false;
  bool stopping_ = false;
  bool bringing_up_ = true;
  std::optional<std::string> failure_;
};

}  // namespace omni::launch

#endif
