#include "process.hpp"

#include "omni/launch/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace omni::test {

namespace {
std::string make_log_path() {
  char tmpl[] = "/tmp/omnirotor-test-XXXXXX.log";
  const int fd = ::mkstemps(tmpl, 4);
  if (fd < 0) throw std::runtime_error("mkstemps failed");
  ::close(fd);
  return tmpl;
}
}  // namespace

Process::Process(std::vector<std::string> argv, Env env) : log_path_(make_log_path()) {
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    ::setpgid(0, 0);
    // A test killed by ctest's timeout runs no destructor: without this its graph would go on
    // flying, and loading the machine, for the rest of the run.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() == 1) ::_exit(127);
    const int fd = ::open(log_path_.c_str(), O_WRONLY | O_TRUNC);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    ::dup2(devnull, STDIN_FILENO);
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    launch::close_inherited_fds();
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);  // also from the parent, so the group exists before we signal it
}

Process::~Process() {
  if (!exit_code_) {
    ::kill(-pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  } else {
    ::kill(-pid_, SIGKILL);  // stragglers of the group, if any
  }
  ::unlink(log_path_.c_str());
}

bool Process::running() {
  if (exit_code_) return false;
  return !wait(std::chrono::milliseconds(0)).has_value();
}

void Process::signal(int signo) {
  if (!exit_code_) ::kill(pid_, signo);
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout) {
  if (exit_code_) return exit_code_;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::string Process::output() const {
  std::ifstream in(log_path_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool Process::group_gone() const {
  return ::kill(-pid_, 0) == -1 && errno == ESRCH;
}

RunResult run(std::vector<std::string> argv, std::chrono::milliseconds timeout, Process::Env env) {
  Process p(std::move(argv), std::move(env));
  RunResult r;
  r.exit_code = p.wait(timeout);
  r.output = p.output();
  return r;
}

}  // namespace omni::test
