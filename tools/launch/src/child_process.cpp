#include "omni/launch/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace omni::launch {

std::map<std::string, std::string> current_environment() {
  std::map<std::string, std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return env;
}

void close_inherited_fds() {
  if (::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC) == 0) return;
  // Kernels before 5.11 have no close_range.
  const long open_max = ::sysconf(_SC_OPEN_MAX);
  for (int fd = 3; fd < (open_max > 0 ? open_max : 1024); ++fd) {
    const int flags = ::fcntl(fd, F_GETFD);
    if (flags >= 0) ::fcntl(fd, F_SETFD, flags | FD_CLOEXEC);
  }
}

ExitStatus exit_status_from_wait(int wait_status) {
  ExitStatus s;
  if (WIFEXITED(wait_status)) s.code = WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) s.signal = WTERMSIG(wait_status);
  return s;
}

SpawnedChild spawn_child(const SpawnRequest& request) {
  // Everything the child needs is built before fork: between fork and exec
  // a multithreaded parent's child may only make async-signal-safe calls.
  std::vector<std::string> argv_store = request.argv;
  std::vector<char*> argv;
  for (auto& a : argv_store) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_store;
  for (const auto& [k, v] : request.env) env_store.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);

  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  for (const int c : request.cpus) CPU_SET(c, &cpus);

  int out[2];
  int err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  if (::pipe2(err, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    throw std::runtime_error("pipe failed");
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {out[0], out[1], err[0], err[1]}) ::close(fd);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the launcher died before prctl
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (int s : {SIGPIPE, SIGINT, SIGTERM, SIGCHLD}) ::sigaction(s, &dfl, nullptr);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(out[1], STDERR_FILENO);
    // Whatever this process has open, its DDS sockets included, stays with it: every service
    // held its launcher's sockets, which kept their ports bound for as long as any service
    // lived. Close-on-exec rather than close, so err[1] lasts until the exec.
    close_inherited_fds();
    // Which step failed, then errno.
    int failure[2] = {0, 0};
    if (!request.cpus.empty() && ::sched_setaffinity(0, sizeof cpus, &cpus) != 0) {
      failure[0] = 1;
    } else {
      ::execve(request.path.c_str(), argv.data(), envp.data());
    }
    failure[1] = errno;
    [[maybe_unused]] auto n = ::write(err[1], failure, sizeof failure);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // from the parent too, so the group exists before it is signalled
  ::close(out[1]);
  ::close(err[1]);
  int failure[2] = {0, 0};
  ssize_t n;
  do {
    n = ::read(err[0], failure, sizeof failure);
  } while (n < 0 && errno == EINTR);
  ::close(err[0]);
  if (n == static_cast<ssize_t>(sizeof failure)) {
    ::close(out[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    throw std::runtime_error(
        request.path + (failure[0] == 1 ? ": cannot pin it to its cpus: " : ": exec failed: ") +
        std::strerror(failure[1]));
  }
  ::fcntl(out[0], F_SETFL, ::fcntl(out[0], F_GETFL) | O_NONBLOCK);
  return SpawnedChild{pid, out[0]};
}

FinishedChild run_child_to_end(const SpawnRequest& request, std::chrono::milliseconds timeout) {
  const SpawnedChild child = spawn_child(request);
  FinishedChild done;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buf[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      done.timed_out = true;
      break;
    }
    pollfd p{child.output_fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) < 0 && errno != EINTR) break;
    const ssize_t n = ::read(child.output_fd, buf, sizeof buf);
    if (n > 0) {
      done.output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0) {
      break;  // every writer closed: the child has ended, or is about to
    } else if (errno != EAGAIN && errno != EINTR) {
      break;
    }
  }
  ::close(child.output_fd);
  // A child may close its output and run on: it too has until the deadline.
  int status = 0;
  pid_t reaped = 0;
  while (!done.timed_out && (reaped = ::waitpid(child.pid, &status, WNOHANG)) == 0) {
    if (std::chrono::steady_clock::now() >= deadline) {
      done.timed_out = true;
    } else {
      ::usleep(1000);
    }
  }
  if (reaped == 0) {
    ::kill(-child.pid, SIGKILL);
    while ((reaped = ::waitpid(child.pid, &status, 0)) < 0 && errno == EINTR) {
    }
  }
  // Reaped by someone else (SIGCHLD ignored), the outcome is unknown: never a pass.
  done.status = reaped == child.pid ? exit_status_from_wait(status) : ExitStatus{255, 0};
  return done;
}

}  // namespace omni::launch
