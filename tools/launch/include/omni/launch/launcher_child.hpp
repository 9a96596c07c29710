#ifndef OMNI_LAUNCH_LAUNCHER_CHILD_HPP
#define OMNI_LAUNCH_LAUNCHER_CHILD_HPP

#include <sys/types.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace omni::launch {

// omni-launch run by a tool that drives the graph (omni-fly, omni-bench-graph): its output
// (every service's, prefixed) goes to a log file, and stop() ends the graph in order (SIGTERM
// to the launcher, which stops the services in reverse), then kills whatever is left of its
// process group. The destructor stops it, so an early return or an exception leaves no process
// behind. An empty `launcher` attaches to a graph that is already running: nothing is started
// or stopped, and pump() only reports that the graph is "up".
class LauncherChild {
 public:
  // stop() waits `stop_budget` for the launcher before it kills what is left: give it the
  // graph's (stop_budget.hpp), or a service that ignores SIGTERM outlives them both.
  LauncherChild(const std::string& launcher, const std::vector<std::string>& args,
                const std::string& log_path,
                std::chrono::milliseconds stop_budget = std::chrono::seconds(30));
  ~LauncherChild();
  LauncherChild(const LauncherChild&) = delete;
  LauncherChild& operator=(const LauncherChild&) = delete;

  // Moves the child's pending output to the log (a full pipe would block the services'
  // logging); false once it has exited.
  bool pump();
  void stop();
  pid_t pid() const { return pid_; }
  // Why the launcher failed, from the log, "" when it logged no error: the refusal of the service
  // its first error names ("omni-NAME: reason", which names the field), else that error line.
  std::string failure_line();
  int exit_code() const { return exit_code_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string log_path_;
  std::FILE* log_ = nullptr;
  int exit_code_ = -1;
  bool attached_ = false;
  std::chrono::milliseconds stop_budget_;
};

}  // namespace omni::launch

#endif
