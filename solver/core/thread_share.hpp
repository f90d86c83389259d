#pragma once
// The calling OpenMP thread's contiguous share [lo, hi) of n items, as a static schedule would
// split them: for stage-by-stage loops inside one parallel region, where each thread must touch
// the same items in every stage (then no barrier is needed between the stages).

#include "core/types.hpp"

#include <omp.h>

#include <cstdint>
#include <utility>

namespace gouge {

inline std::pair<Index, Index> static_share(Index n) {
    const std::int64_t threads = omp_get_num_threads(), me = omp_get_thread_num();
    return {static_cast<Index>(n * me / threads), static_cast<Index>(n * (me + 1) / threads)};
}

}  // namespace gouge
