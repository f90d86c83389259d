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
#include <vector>

namespace gouge::bench {

inline double core_round_trip_ns(int rounds = 20000) {
    std::vector<double> bursts;
    for (int burst = 0; burst < 5; ++burst) {
        alignas(64) std::atomic<int> flag{0};
        double seconds = 0.0;
#pragma omp parallel num_threads(2)
        {
            if (omp_get_num_threads() == 2) {
                const int me = omp_get_thread_num();
#pragma omp barrier
                const auto start = std::chrono::steady_clock::now();
                for (int r = 0; r < rounds; ++r) {
                    if (me == 0) {
                        flag.store(2 * r + 1, std::memory_order_release);
                        while (flag.load(std::memory_order_acquire) != 2 * r + 2) {
                        }
                    } else {
                        while (flag.load(std::memory_order_acquire) != 2 * r + 1) {
                        }
                        flag.store(2 * r + 2, std::memory_order_release);
                    }
                }
                if (me == 0)
                    seconds =
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                            .count();
            }
        }
        bursts.push_back(seconds / rounds * 1e9);
    }
    std::sort(bursts.begin(), bursts.end());
    return bursts[bursts.size() / 2];
}

}  // namespace gouge::bench
