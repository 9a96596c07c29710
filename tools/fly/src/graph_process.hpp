#ifndef OMNI_FLY_GRAPH_PROCESS_HPP
#define OMNI_FLY_GRAPH_PROCESS_HPP

#include <sys/types.h>

#include <cstdio>
#include <string>
#include <vector>

namespace omni::fly {

// omni-launch as a child: its output (every service's, prefixed) goes to a log file, and
// stop() ends the graph in order (SIGTERM to the launcher), then kills what is left.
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
};

}  // namespace omni::fly

#endif
