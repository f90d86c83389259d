#include "core/stop.hpp"

#include <atomic>
#include <csignal>

namespace gouge {

namespace {
std::atomic<int> requested{0};
std::atomic<bool (*)()> poll_hook{nullptr};
thread_local unsigned polls = 0;
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int signal) {
    request_stop(signal);  // one atomic store: async-signal-safe
}
}  // namespace

void request_stop(int signal) {
    requested.store(signal, std::memory_order_relaxed);
}

void install_stop_handlers() {
    struct sigaction sa = {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;  // the second signal takes its default action
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

void set_stop_poll(bool (*poll)()) {
    poll_hook.store(poll);
}

bool stop_requested() {
    if (requested.load(std::memory_order_relaxed) != 0) return true;
    bool (*poll)() = poll_hook.load(std::memory_order_relaxed);
    if (poll && (++polls & 1023u) == 0 && poll()) request_stop(SIGTERM);
    return requested.load(std::memory_order_relaxed) != 0;
}

int stop_signal() {
    return requested.load(std::memory_order_relaxed);
}

std::string stop_signal_name() {
    switch (stop_signal()) {
    case SIGINT:
        return "SIGINT";
    case SIGTERM:
        return "SIGTERM";
    case 0:
        return "none";
    default:
        return "signal " + std::to_string(stop_signal());
    }
}

int stop_exit_code() {
    return 128 + stop_signal();
}

}  // namespace gouge
