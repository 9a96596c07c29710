#ifndef OMNI_LAUNCH_CHILD_PROCESS_HPP
#define OMNI_LAUNCH_CHILD_PROCESS_HPP

#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "omni/launch/restart_tracker.hpp"

namespace omni::launch {

struct SpawnRequest {
  std::string path;                        // absolute path of the executable
  std::vector<std::string> argv;           // argv[0] included
  std::map<std::string, std::string> env;  // the complete environment
  std::vector<int> cpus;                   // its CPU affinity; empty: the parent's
};

struct SpawnedChild {
  pid_t pid = -1;      // also its process group id
  int output_fd = -1;  // stdout and stderr, read end, non-blocking
};

// Starts a child in its own process group (so a terminal's Ctrl-C reaches
// only the launcher, which then stops the graph in order), with stdout and
// stderr on one pipe and stdin on /dev/null. The child gets SIGTERM should
// the launcher die, so a killed launcher leaves no orphans. Throws
// std::runtime_error when the exec itself fails or the CPU affinity cannot be
// set (reported by the child over a close-on-exec pipe, so the error is
// synchronous). Call from the thread that will outlive the children: the
// parent-death signal follows it.
SpawnedChild spawn_child(const SpawnRequest& request);

struct FinishedChild {
  ExitStatus status;
  std::string output;  // stdout and stderr together
  bool timed_out = false;
};

// Runs a child as spawn_child does and waits for it to end, for at most `timeout`; a child
// still running then is killed with its process group.
FinishedChild run_child_to_end(const SpawnRequest& request, std::chrono::milliseconds timeout);

// Marks every descriptor above stderr close-on-exec, so an exec'd child starts with stdin,
// stdout and stderr only. Async-signal-safe: for use between fork and exec.
void close_inherited_fds();

// The environment of this process, as a map.
std::map<std::string, std::string> current_environment();

ExitStatus exit_status_from_wait(int wait_status);

}  // namespace omni::launch

#endif
