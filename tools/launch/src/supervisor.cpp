#include "omni/launch/supervisor.hpp"

#include <poll.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "omni/bus/options.hpp"
#include "omni/bus/qos.hpp"
#include "omni/launch/binary_search.hpp"
#include "omni/launch/child_process.hpp"
#include "omni/launch/service_environment.hpp"
#include "omni/launch/start_order.hpp"
#include "omni/msg/health.hpp"

namespace omni::launch {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string describe(ExitStatus s) {
  if (s.signal != 0) {
    return "killed by signal " + std::to_string(s.signal) +
           (s.stopped_by_signal() ? " (asked to stop)" : "");
  }
  if (s.stopped_late()) {
    return "exit code " + std::to_string(s.code) + " (asked to stop, its stop deadline ended it)";
  }
  return "exit code " + std::to_string(s.code);
}

const char* state_text(std::uint8_t state) {
  switch (state) {
    case msg::SERVICE_OK:
      return "ok";
    case msg::SERVICE_DEGRADED:
      return "degraded";
    case msg::SERVICE_NOT_IMPLEMENTED:
      return "not-implemented";
    default:
      return "?";
  }
}

bus::NodeOptions watch_options(const GraphSpec& g) {
  bus::NodeOptions o;
  if (!bus::parse_backend(g.dds, o.backend)) throw std::invalid_argument("dds: " + g.dds);
  o.domain = g.domain;
  if (!bus::parse_qos_profile(g.qos_profile, o.profile)) {
    throw std::invalid_argument("qos_profile: " + g.qos_profile);
  }
  return o;
}

}  // namespace

Supervisor::Supervisor(GraphSpec graph, LaunchOptions options)
    : graph_(std::move(graph)), options_(std::move(options)) {
  order_ = start_order(graph_);
  const auto paths = require_service_binaries(graph_, search_dirs(options_.bin_dirs));
  services_.resize(graph_.services.size());
  for (std::size_t i = 0; i < graph_.services.size(); ++i) {
    Service& s = services_[i];
    s.spec = &graph_.services[i];
    s.path = paths[i];
    s.tracker = RestartTracker(s.spec->restart, s.spec->backoff, s.spec->max_restarts);
    by_name_[s.spec->name] = i;
  }
  // Blocked before the DDS threads exist, so every thread inherits the mask
  // and the signals arrive only through the signalfd.
  sigset_t mask;
  sigemptyset(&mask);
  for (int sig : {SIGINT, SIGTERM, SIGCHLD, SIGHUP}) sigaddset(&mask, sig);
  ::pthread_sigmask(SIG_BLOCK, &mask, nullptr);
  ::signal(SIGPIPE, SIG_IGN);  // a reader of our stdout going away must not kill the graph
  signal_fd_ = ::signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK);
  if (signal_fd_ < 0) throw std::runtime_error("signalfd failed");
  health_ = std::make_unique<HealthWatch>(watch_options(graph_));
}

Supervisor::~Supervisor() {
  kill_all();
  health_.reset();
  if (signal_fd_ >= 0) ::close(signal_fd_);
}

void Supervisor::emit(const std::string& text) const {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(STDOUT_FILENO, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && errno == EAGAIN) {
      pollfd p{STDOUT_FILENO, POLLOUT, 0};
      ::poll(&p, 1, 100);
    } else {
      return;  // stdout closed: the graph keeps running, its output is dropped
    }
  }
}

std::map<std::string, std::string> Supervisor::environment_for(const Service& s) const {
  return service_environment(graph_, *s.spec, s.tracker.restarts());
}

void Supervisor::start(Service& s) {
  SpawnRequest req;
  req.path = s.path;
  req.argv.push_back(s.path);
  req.argv.insert(req.argv.end(), s.spec->args.begin(), s.spec->args.end());
  req.env = environment_for(s);
  req.cpus = s.spec->cpus;
  s.prefixer = std::make_unique<LinePrefixer>(s.spec->name);
  s.started = Clock::now();
  s.warned_slow = false;
  try {
    const SpawnedChild child = spawn_child(req);
    s.pid = child.pid;
    s.fd = child.output_fd;
    s.state = State::kStarting;
    spdlog::info("started {} (pid {}{})", s.spec->name, s.pid,
                 s.tracker.restarts() > 0 ? ", restart " + std::to_string(s.tracker.restarts())
                                          : std::string());
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", s.spec->name, e.what());
    s.pid = -1;
    on_exit(s, ExitStatus{127, 0});
  }
}

bool Supervisor::deps_up(const Service& s) const {
  for (const auto& dep : s.spec->after) {
    if (services_[by_name_.at(dep)].state != State::kUp) return false;
  }
  return true;
}

void Supervisor::step(Service& s) {
  switch (s.state) {
    case State::kWaiting:
      if (deps_up(s)) start(s);
      break;
    case State::kBackoff:
      if (Clock::now() >= s.restart_at) start(s);
      break;
    case State::kStarting: {
      bool up = false;
      if (s.spec->health) {
        const auto h = health_->latest(s.pid);
        if (h && counts_as_healthy(h->state)) {
          up = true;
          spdlog::info("{} healthy (pid {}, {}, restarts {}) after {:.2f} s", s.spec->name, s.pid,
                       state_text(h->state), h->restarts, seconds_since(s.started));
        }
      } else if (seconds_since(s.started) >= s.spec->ready_after_s) {
        up = true;
        spdlog::info("{} running (pid {}; reports no health)", s.spec->name, s.pid);
      }
      if (up) {
        s.state = State::kUp;
        s.ever_healthy = true;
        if (!bringing_up_) write_ready_file();
      } else if (seconds_since(s.started) > s.spec->health_timeout_s && !s.warned_slow) {
        s.warned_slow = true;
        const std::string what =
            fmt::format("{} (pid {}) did not report healthy within {:g} s (health_timeout_s)",
                        s.spec->name, s.pid, s.spec->health_timeout_s);
        if (bringing_up_) {
          failure_ = what;
        } else {
          spdlog::warn("{}", what);
        }
      }
      break;
    }
    case State::kUp:
    case State::kDown:
    case State::kStopped:
      break;
  }
}

void Supervisor::on_exit(Service& s, ExitStatus status) {
  const double ran = seconds_since(s.started);
  if (s.pid > 0) {
    read_output(s, true);
    ::kill(-s.pid, SIGKILL);  // whatever it left in its group goes with it
    health_->forget(s.pid);
  }
  if (s.fd >= 0) ::close(s.fd);
  s.fd = -1;
  const pid_t old = s.pid;
  s.pid = -1;
  // Killed by a stop signal it was asked to stop: the graph's end is no failure for it.
  s.last_failed = status.failed() && !status.stopped_by_signal();
  if (stopping_) {
    s.state = State::kStopped;
    spdlog::info("stopped {} (pid {}, {})", s.spec->name, old, describe(status));
    return;
  }
  if (bringing_up_ && !s.ever_healthy) {
    s.state = State::kDown;
    failure_ = s.spec->name + " (pid " + std::to_string(old) + ") ended before it was healthy, " +
               describe(status);
    return;
  }
  if (const auto delay = s.tracker.on_exit(status, ran)) {
    s.state = State::kBackoff;
    s.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(*delay));
    spdlog::warn("{} (pid {}) ended, {}; restart {} in {:.1f} s (policy {})", s.spec->name, old,
                 describe(status), s.tracker.restarts(), *delay, to_string(s.spec->restart));
  } else {
    s.state = State::kDown;
    const std::string why = s.tracker.limit_reached()
                                ? std::string("max_restarts reached")
                                : std::string("policy ") + to_string(s.spec->restart);
    spdlog::warn("{} (pid {}) ended, {}; stays down ({})", s.spec->name, old, describe(status),
                 why);
    // The graph can no longer come up whole, and what waits on this service would wait for ever.
    if (bringing_up_) {
      failure_ = s.spec->name + " (pid " + std::to_string(old) + ") ended during the bring-up, " +
                 describe(status) + ", and stays down (" + why + ")";
    }
  }
}

void Supervisor::read_output(Service& s, bool until_eof) {
  if (s.fd < 0) return;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(s.fd, buf, sizeof buf);
    if (n > 0) {
      emit(s.prefixer->feed(std::string_view(buf, static_cast<std::size_t>(n))));
      if (!until_eof) return;  // one chunk per wake-up keeps processes fair
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) {
      emit(s.prefixer->flush());
      ::close(s.fd);
      s.fd = -1;
    }
    if (n < 0 && until_eof) emit(s.prefixer->flush());
    return;  // EAGAIN: nothing more for now
  }
}

void Supervisor::reap() {
  for (;;) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) return;
    for (auto& s : services_) {
      if (s.pid == pid) {
        ExitStatus ended = exit_status_from_wait(status);
        ended.has_stop_deadline = s.spec->health;
        on_exit(s, ended);
        break;
      }
    }
  }
}

void Supervisor::pump(std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds{{signal_fd_, POLLIN, 0}};
  std::vector<Service*> owners{nullptr};
  for (auto& s : services_) {
    if (s.fd >= 0) {
      fds.push_back({s.fd, POLLIN, 0});
      owners.push_back(&s);
    }
  }
  const int n = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  if (n <= 0) {
    reap();
    return;
  }
  for (std::size_t i = 1; i < fds.size(); ++i) {
    if (fds[i].revents != 0) read_output(*owners[i], false);
  }
  if (fds[0].revents & POLLIN) {
    signalfd_siginfo info{};
    while (::read(signal_fd_, &info, sizeof info) == sizeof info) {
      if (info.ssi_signo == SIGCHLD) continue;  // reaped below, whoever it was
      spdlog::info("{}: {}", ::strsignal(static_cast<int>(info.ssi_signo)),
                   stopping_ ? "killing the graph now" : "stopping the graph");
      if (stopping_) kill_all();
      stop_requested_ = true;
    }
  }
  reap();
}

void Supervisor::write_ready_file() const {
  if (options_.ready_file.empty()) return;
  const std::string tmp = options_.ready_file + ".tmp";
  {
    std::ofstream out(tmp);
    for (const auto i : order_) {
      const Service& s = services_[i];
      if (s.pid > 0) out << s.spec->name << ' ' << s.pid << '\n';
    }
  }
  std::rename(tmp.c_str(), options_.ready_file.c_str());
}

void Supervisor::kill_all() {
  for (auto& s : services_) {
    if (s.pid > 0) ::kill(-s.pid, SIGKILL);
  }
}

void Supervisor::stop_all() {
  stopping_ = true;
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    Service& s = services_[*it];
    if (s.pid <= 0) {
      if (s.state != State::kDown) s.state = State::kStopped;
      continue;
    }
    spdlog::info("stopping {} (pid {})", s.spec->name, s.pid);
    ::kill(-s.pid, SIGTERM);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(s.spec->stop_timeout_s));
    while (s.pid > 0 && Clock::now() < deadline) pump(std::chrono::milliseconds(20));
    if (s.pid > 0) {
      spdlog::warn("{} (pid {}) ignored SIGTERM for {:.1f} s (stop_timeout_s); killing it",
                   s.spec->name, s.pid, s.spec->stop_timeout_s);
      ::kill(-s.pid, SIGKILL);
      while (s.pid > 0) pump(std::chrono::milliseconds(20));
    }
  }
}

int Supervisor::run() {
  spdlog::info("graph '{}': {} services on {} domain {} ({} QoS)", graph_.name, services_.size(),
               graph_.dds, graph_.domain, graph_.qos_profile);
  int rc = kExitStopped;
  while (!stop_requested_) {
    for (const auto i : order_) step(services_[i]);
    if (bringing_up_) {
      if (failure_) {
        spdlog::error("bring-up failed: {}", *failure_);
        rc = kExitBringUpFailed;
        break;
      }
      bool all_up = true;
      for (const auto& s : services_) all_up = all_up && s.state == State::kUp;
      if (all_up) {
        bringing_up_ = false;
        spdlog::info("graph '{}' up: {} services healthy", graph_.name, services_.size());
        write_ready_file();
      }
    } else {
      bool all_down = true;
      bool any_failed = false;
      for (const auto& s : services_) {
        all_down = all_down && s.state == State::kDown;
        any_failed = any_failed || s.last_failed;
      }
      if (all_down) {
        spdlog::warn("every service has ended");
        rc = any_failed ? kExitServicesFailed : kExitStopped;
        break;
      }
    }
    pump(std::chrono::milliseconds(50));
  }
  stop_all();
  if (!options_.ready_file.empty()) ::unlink(options_.ready_file.c_str());
  spdlog::info("graph '{}' stopped", graph_.name);
  return rc;
}

}  // namespace omni::launch
