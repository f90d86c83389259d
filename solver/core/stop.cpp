#include "core/stop.hpp"

#include <atomic>
#include <csignal>
#include <cstdint>
#include <ctime>

namespace gouge {

namespace {
// A signal within this time of the first is the same request delivered twice: `timeout` sends
// its signal to the child and then to the whole process group, a batch system or a terminal may
// do likewise. A later one is a user who does not want to wait.
constexpr std::int64_t same_request_ns = 1'000'000'000;

std::atomic<int> requested{0};
std::atomic<std::int64_t> first_signal_ns{0};  // CLOCK_MONOTONIC of the first signal (0: none)
std::atomic<bool (*)()> poll_hook{nullptr};
thread_local unsigned polls = 0;
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");
static_assert(std::atomic<std::int64_t>::is_always_lock_free,
              "the signal handler needs a lock-free clock");

// Only async-signal-safe calls: lock-free atomics, clock_gettime, signal, raise.
extern "C" void on_stop_signal(int signal) {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const std::int64_t ns = std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec + 1;
    std::int64_t first = 0;
    if (first_signal_ns.compare_exchange_strong(first, ns)) {
        request_stop(signal);
        return;
    }
    if (ns - first < same_request_ns) return;
    std::signal(signal, SIG_DFL);  // the default action: the process ends at once
    std::raise(signal);
}
}  // namespace

void request_stop(int signal) {
    requested.store(signal, std::memory_order_relaxed);
}

void install_stop_handlers() {
    struct sigaction sa = {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // the handler itself passes a later signal to the default action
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
