#ifndef OMNI_FLY_GRAPH_PROCESS_HPP
#define OMNI_FLY_GRAPH_PROCESS_HPP

#include <sys/types.h>

#include <cstdio>
#include <string>
#include <vector>

namespace omni::fly {

// Which services of a graph play the HAL (its health and arm ack are awaited) and the
// simulated vehicle (it takes the lockstep, seed and scenario flags). hal-sim is both; a graph
// with hal-px4 flies the PX4 emulator (deploy/graphs/px4-emulated.yaml). Names already set in
// `hal` / `physics` are kept; throws when the graph file cannot be read.
void resolve_hal_roles(const std::string& graph_file, std::string& hal, std::string& physics);

// omni-launch as a child: its output (every service's, prefixed) goes to a log file, and
// stop() ends the graph in order (SIGTERM to the launcher), then kills what is left.
// An empty `launcher` attaches to a graph that is already running (omni-fly --attach): nothing
// is started or stopped, and pump() only reports that the graph is "up".
class GraphProcess {
 public:
  GraphProcess(const std::string& launcher, const std::vector<std::string>& args,
               const std::string& log_path);
  ~GraphProcess();
  GraphProcess(const GraphProcess&) = delete;
  GraphProcess& operator=(const GraphProcess&) = delete;

  // Moves the child's pending output to the log; false once it has exited.
  bool pump();
  void stop();
  int exit_code() const { return exit_code_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::FILE* log_ = nullptr;
  int exit_code_ = -1;
  bool attached_ = false;
};

}  // namespace omni::fly

#endif
