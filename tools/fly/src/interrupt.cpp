#include "omni/fly/interrupt.hpp"

#include <csignal>

#include "omni/bus/signals.hpp"

namespace omni::fly {

namespace {

volatile std::sig_atomic_t g_signal = 0;

void on_signal(int signo) {
  if (g_signal == 0) g_signal = signo;
  // A second SIGINT or SIGTERM ends omni-fly at once. sigaction, not std::signal: only sigaction
  // may change another signal's handler from inside a handler. SIGHUP stays caught: a terminal
  // that goes away sends it twice (the shell passes its own on, then the session ends).
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(SIGINT, &dfl, nullptr);
  sigaction(SIGTERM, &dfl, nullptr);
}

}  // namespace

void install_interrupt_handlers() {
  bus::on_stop_signals(on_signal, 0);
}

int interrupted() {
  return g_signal;
}

const char* signal_name(int signo) {
  switch (signo) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a stop signal";
  }
}

}  // namespace omni::fly
