#pragma once
// Round trip of one cache line between two OpenMP threads, in nanoseconds (median of 5 bursts).
//
// On a virtual machine the host decides where our two vCPUs run: on one core complex a line moves
// between them in ~70 ns one way, across complexes or sockets in ~200 ns. Every cache line that
// two threads share in a step pays it, so the same binary scales 1.3x or 1.9x on two threads
// depending on the placement of the hour. The benches print this figure beside their ratios.

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <vector>

namespace gouge::bench {

// NaN when two threads on two processors are not available. A burst stops after ~20 ms, so a
// machine where the two threads share one busy core gives a (large) figure quickly, not a hang.
inline double core_round_trip_ns() {
    const double none = std::numeric_limits<double>::quiet_NaN();
    if (omp_get_num_procs() < 2) return none;
    std::vector<double> bursts;
    for (int burst = 0; burst < 5; ++burst) {
        alignas(64) std::atomic<int> flag{0};
        std::atomic<bool> stop{false};
        int rounds = 0;
        double seconds = 0.0;
        bool paired = false;
#pragma omp parallel num_threads(2)
        {
            if (omp_get_num_threads() == 2) {
                const int me = omp_get_thread_num();
                if (me == 0) paired = true;
                const auto start = std::chrono::steady_clock::now();
                for (int r = 0;; ++r) {
                    if (me == 0) {
                        // Thread 0 decides, before it starts round r, whether r is the last.
                        if (r % 256 == 0 && std::chrono::steady_clock::now() - start >
                                                std::chrono::milliseconds(20))
                            stop.store(true, std::memory_order_relaxed);
                        flag.store(2 * r + 1, std::memory_order_release);
                        while (flag.load(std::memory_order_acquire) != 2 * r + 2) {
                        }
                        if (stop.load(std::memory_order_relaxed)) {
                            rounds = r + 1;
                            seconds = std::chrono::duration<double>(
                                          std::chrono::steady_clock::now() - start)
                                          .count();
                            break;
                        }
                    } else {
                        while (flag.load(std::memory_order_acquire) != 2 * r + 1) {
                        }
                        // Visible here: thread 0 set it before its release store of round r.
                        const bool last = stop.load(std::memory_order_relaxed);
                        flag.store(2 * r + 2, std::memory_order_release);
                        if (last) break;
                    }
                }
            }
        }
        if (!paired || rounds == 0) return none;
        bursts.push_back(seconds / rounds * 1e9);
    }
    std::sort(bursts.begin(), bursts.end());
    return bursts[bursts.size() / 2];
}

}  // namespace gouge::bench
