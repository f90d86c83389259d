#pragma once
// A clean stop asked for by a signal. The programs install the handlers; the step loop polls
// stop_requested() between steps and throws Interrupted, so a run ends with its state whole and
// nothing half-written under a final name. A second signal more than a second after the first
// ends the process at once (the default action), for a user who does not want to wait; one
// sooner is the same request delivered twice (`timeout` signals the child and then its process
// group) and changes nothing.

#include <stdexcept>
#include <string>

namespace gouge {

struct Interrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
};

void install_stop_handlers();  // SIGINT and SIGTERM
bool stop_requested();
int stop_signal();  // the signal that asked (0: none)
std::string stop_signal_name();
// The exit status of a process stopped by this signal, as a shell reports it (128 + signal).
int stop_exit_code();
void request_stop(int signal);  // what the handler does; also for tests
// A process whose stop may also come from elsewhere (an MPI worker told by its scheduler) sets a
// poll: stop_requested() calls it every 1024th time and stops (as SIGTERM) when it says so.
void set_stop_poll(bool (*poll)());

}  // namespace gouge
