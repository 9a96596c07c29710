#ifndef OMNI_FLY_INTERRUPT_HPP
#define OMNI_FLY_INTERRUPT_HPP

namespace omni::fly {

// SIGINT, SIGTERM or SIGHUP (a terminal or SSH session gone) ends a flight as a failure, not the
// process: the graph is stopped, the recording flushed and the report written, as for any flight
// that did not complete. A second SIGINT or SIGTERM ends omni-fly at once (the recording is on
// disk within a second, and the launcher still stops the graph, having been told to by its
// parent's death); a second SIGHUP changes nothing, since a terminal that goes away sends two.
// Under nohup SIGHUP stays ignored.
void install_interrupt_handlers();
// The signal that interrupted the flight, or 0.
int interrupted();
const char* signal_name(int signo);

}  // namespace omni::fly

#endif
