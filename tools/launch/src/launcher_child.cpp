#include "omni/launch/launcher_child.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <thread>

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
  std::string line, error;
  while (std::getline(in, line)) {
    // A service that refused its flags or config says "omni-NAME: reason" (ServiceMain), behind
    // the launcher's "[NAME] " prefix: the cause, where the launcher's own error is its effect.
    const std::size_t at = line.find("] omni-");
    if (line.starts_with("[") && at != std::string::npos &&
        line.find(": ", at) != std::string::npos && line.find("] [", at) == std::string::npos) {
      return line.size() > 400 ? line.substr(0, 400) : line;
    }
    if (error.empty() && line.find("[error]") != std::string::npos) error = line;
  }
  return error.size() > 400 ? error.substr(0, 400) : error;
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
