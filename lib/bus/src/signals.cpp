#include "omni/bus/signals.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <mutex>

namespace omni::bus {
namespace {

std::atomic<int> g_fd{-1};
std::atomic<bool> g_requested{false};

void on_signal(int /*signo*/) {
  // The fd first: a thread that sees the flag and begins the stop must find the fd readable, or
  // the stop deadline takes a stop that was asked for as one the service began itself (exit 1,
  // restarted under on-failure, instead of 124, left down).
  const int fd = g_fd.load();
  if (fd >= 0) {
    const std::uint64_t one = 1;
    // Nothing useful can be done about a failed write inside a handler.
    [[maybe_unused]] const ssize_t n = ::write(fd, &one, sizeof one);
  }
  g_requested.store(true);
}

}  // namespace

void install_shutdown_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_fd.store(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC));
    on_stop_signals(on_signal, SA_RESTART);
  });
}

void on_stop_signals(void (*handler)(int), int sa_flags) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = sa_flags;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // Started under nohup, a process means to outlive its terminal: that is kept.
  struct sigaction hup {};
  if (sigaction(SIGHUP, nullptr, &hup) == 0 && hup.sa_handler != SIG_IGN) {
    sigaction(SIGHUP, &sa, nullptr);
  }
}

bool shutdown_requested() {
  return g_requested.load();
}

int shutdown_fd() {
  return g_fd.load();
}

void request_shutdown() {
  on_signal(0);
}

}  // namespace omni::bus
