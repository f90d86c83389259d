// The stop handlers: the first SIGINT or SIGTERM asks for a clean stop; the same signal delivered
// again at once (as `timeout` does: to the child, then to its process group) changes nothing; a
// signal more than a second later ends the process with the default action. Each case runs in a
// forked child (a death test), so the handlers and the flag never touch the test process.
#include "core/stop.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>
#include <unistd.h>

namespace {

// Exit codes of the child, each naming what went wrong.
constexpr int stopped_cleanly = 0;
constexpr int stop_not_requested = 3;
constexpr int wrong_signal = 4;

[[noreturn]] void signal_twice_at_once(int signal) {
    gouge::install_stop_handlers();
    std::raise(signal);
    std::raise(signal);
    if (!gouge::stop_requested()) _exit(stop_not_requested);
    _exit(gouge::stop_signal() == signal ? stopped_cleanly : wrong_signal);
}

[[noreturn]] void signal_again_after(int signal, std::chrono::milliseconds wait) {
    gouge::install_stop_handlers();
    std::raise(signal);
    if (!gouge::stop_requested()) _exit(stop_not_requested);
    std::this_thread::sleep_for(wait);
    std::raise(signal);
    _exit(stopped_cleanly);  // not reached when the second signal ends the process
}

}  // namespace

TEST(StopSignal, TheSameSignalTwiceAtOnceIsOneCleanStop) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(signal_twice_at_once(SIGTERM), testing::ExitedWithCode(stopped_cleanly), "");
    EXPECT_EXIT(signal_twice_at_once(SIGINT), testing::ExitedWithCode(stopped_cleanly), "");
}

TEST(StopSignal, ASignalMoreThanASecondLaterEndsTheProcessAtOnce) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_EXIT(signal_again_after(SIGTERM, std::chrono::milliseconds(1300)),
                testing::KilledBySignal(SIGTERM), "");
    EXPECT_EXIT(signal_again_after(SIGINT, std::chrono::milliseconds(1300)),
                testing::KilledBySignal(SIGINT), "");
    // Within the second: still the one clean stop.
    EXPECT_EXIT(signal_again_after(SIGTERM, std::chrono::milliseconds(200)),
                testing::ExitedWithCode(stopped_cleanly), "");
}
