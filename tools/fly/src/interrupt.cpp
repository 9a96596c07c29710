#include "omni/fly/interrupt.hpp"

#include <csignal>

#include "omni/bus/signals.hpp"

namespace omni::fly {

namespace {

volatile std::sig_atomic_t g_signal = 0;

void on_signal(int signo) {
  if (g_signal == 0) g_signal = signo;
  // Whichever comes next, SIGINT or SIGTERM, ends omni-fly at once.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

}  // namespace

void install_interrupt_handlers() {
  bus::on_stop_signals(on_signal, 0);
}

int interrupted() {
  return g_signal;
}

}  // namespace omni::fly
