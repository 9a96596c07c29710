#ifndef OMNI_BUS_SIGNALS_HPP
#define OMNI_BUS_SIGNALS_HPP

namespace omni::bus {

// Turns SIGINT, SIGTERM and SIGHUP into a clean stop of every executor in the
// process: the handler only writes to an eventfd that each spin() also
// watches, which is async-signal-safe. SIGHUP too, as omni-launch does: a
// service run by hand from a terminal that goes away (an SSH session dropped)
// stops cleanly rather than by the default action; one started under nohup
// (SIGHUP ignored) keeps ignoring it. Idempotent.
void install_shutdown_handlers();
bool shutdown_requested();
// The eventfd the executors poll; -1 until install_shutdown_handlers().
int shutdown_fd();
// For tests: behaves as if a signal had arrived.
void request_shutdown();
// Sets `handler` for those three signals with `sa_flags`, for a program that ends its own way
// (omni-fly) instead of stopping its executors.
void on_stop_signals(void (*handler)(int), int sa_flags);

}  // namespace omni::bus

#endif  // OMNI_BUS_SIGNALS_HPP
