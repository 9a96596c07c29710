#include "omni/launch/launcher_child.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "omni/launch/child_process.hpp"

namespace omni::launch {

LauncherChild::LauncherChild(const std::string& launcher, const std::vector<std::string>& args,
                             const std::string& log_path, std::chrono::milliseconds stop_budget)
    : log_path_(log_path), stop_budget_(stop_budget) {
  log_ = std::fopen(log_path.c_str(), "w");
  if (!log_) throw std::runtime_error("cannot write " + log_path);
  if (launcher.empty()) {
    attached_ = true;
    return;
  }
  SpawnRequest req;
  req.path = launcher;
  req.argv.push_back(launcher);
  req.argv.insert(req.argv.end(), args.begin(), args.end());
  req.env = current_environment();
  const SpawnedChild child = spawn_child(req);
  pid_ = child.pid;
  fd_ = child.output_fd;
}

LauncherChild::~LauncherChild() {
  stop();
  if (log_) std::fclose(log_);
}

bool LauncherChild::pump() {
  if (attached_) return true;
  char buf[8192];
  for (;;) {
    const ssize_t n = fd_ >= 0 ? ::read(fd_, buf, sizeof buf) : 0;
    if (n <= 0) break;
    std::fwrite(buf, 1, static_cast<std::size_t>(n), log_);
  }
  if (pid_ < 0) return false;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return false;
  }
  return true;
}

std::string LauncherChild::failure_line() {
  pump();
  if (!log_) return {};
  std::fflush(log_);
  std::ifstream in(log_path_);
  // Each service's last "omni-NAME: reason" (ServiceMain's refusal of its flags or config, which
  // names the field) before the launcher's first error, which names the service it is about. A
  // line of that shape after it (a stop deadline's, as the graph goes down) is no cause.
  std::vector<std::pair<std::string, std::string>> refusals;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("[launch] [error]") != std::string::npos) {
      for (auto it = refusals.rbegin(); it != refusals.rend(); ++it) {
        if (line.find(" " + it->first + " (pid ") != std::string::npos) return it->second;
      }
      return line;
    }
    if (!line.starts_with("[")) continue;
    const std::size_t close = line.find("] ");
    if (close == std::string::npos) continue;
    const std::string name = line.substr(1, close - 1);
    const std::string says = "omni-" + name + ": ";
    if (line.compare(close + 2, says.size(), says) == 0) {
      refusals.emplace_back(name, line.size() > 400 ? line.substr(0, 400) : line);
    }
  }
  return {};
}

void LauncherChild::stop() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    // The launcher stops the services in reverse order; give it their stop timeouts.
    const auto deadline = std::chrono::steady_clock::now() + stop_budget_;
    while (pump() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (pid_ > 0) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  pump();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (log_) std::fflush(log_);
}

}  // namespace omni::launch
