#include "omni/fly/interrupt.hpp"

#include <csignal>

namespace omni::fly {

namespace {

volatile std::sig_atomic_t g_signal = 0;

void on_signal(int signo) {
  g_signal = signo;
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interrupted() {
  return g_signal;
}

}  // namespace omni::fly
