#include "omni/fly/interrupt.hpp"

#include <csignal>

#include "omni/bus/signals.hpp"

namespace omni::fly {

namespace {

volatile std::sig_atomic_t g_signal = 0;

void on_signal(int signo) {
  if (g_signal == 0) g_signal = signo;
  // Whichever comes next, SIGINT or SIGTERM, ends omni-fly at once. sigaction, not std::signal:
  // only sigaction may change another signal's handler from inside a handler.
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

}  // namespace omni::fly
