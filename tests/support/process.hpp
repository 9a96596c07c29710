#ifndef OMNI_TESTS_SUPPORT_PROCESS_HPP
#define OMNI_TESTS_SUPPORT_PROCESS_HPP

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace omni::test {

// A child process in its own process group, with stdout and stderr in a log
// file. The destructor kills the whole group and reaps it, so a failing test
// leaves no orphans behind.
class Process {
 public:
  using Env = std::vector<std::pair<std::string, std::string>>;
  explicit Process(std::vector<std::string> argv, Env env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int signo);
  // The exit code (128 + signal when killed), or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  std::string output() const;
  // True when no process of the group is left (children included).
  bool group_gone() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string log_path_;
};

struct RunResult {
  std::optional<int> exit_code;  // nullopt: timed out and killed
  std::string output;
};
RunResult run(std::vector<std::string> argv, std::chrono::milliseconds timeout,
              Process::Env env = {});

}  // namespace omni::test

#endif
