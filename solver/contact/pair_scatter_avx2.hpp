#pragma once
// The scatter of the pair loop four pairs at a time with AVX2, for the builds that have it
// (-march=native on any recent x86, or x86-64-v3). It moves data and adds: every value it
// stores is the one the scalar loop of force_field.cpp stores (the same IEEE operations in the
// same order), so results do not depend on which path ran. Without AVX2 the scalar loop runs
// alone.

#if defined(__AVX2__)

#include "contact/hooke_cundall_strack.hpp"
#include "contact/pair_batch.hpp"

#include <cstddef>
#include <cstdint>
#include <immintrin.h>

namespace gouge::avx2 {

// Four rows (one component of 4 pairs each) to four columns (the components of one pair each).
inline void transpose(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d out[4]) {
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
    out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
    out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// to[0..2] += the first three lanes of v (as two loads, adds and stores: x, y and z, so that
// nothing beside the three is touched).
inline void add3(double* to, __m256d v) {
    _mm_storeu_pd(to, _mm_add_pd(_mm_loadu_pd(to), _mm256_castpd256_pd128(v)));
    _mm_store_sd(to + 2, _mm_add_sd(_mm_load_sd(to + 2), _mm256_extractf128_pd(v, 1)));
}
inline void store3(double* to, __m256d v) {
    _mm_storeu_pd(to, _mm256_castpd256_pd128(v));
    _mm_store_sd(to + 2, _mm256_extractf128_pd(v, 1));
}

// The scatter of batch pairs [0, count4) (count4 a multiple of 4), as scatter_batch's scalar
// loop does it, pair by pair in order: history and state; the partner's share added to its sum
// (`direct`) or stored per pair; the owner's force and torque added. Each pair's components are
// brought together by a transpose, and every sum gets the same additions as the scalar loop's.
template <bool direct>
inline void scatter_batch(double* f, double* t, ShearHistory* history, std::uint8_t* state,
                          double* share_f, double* share_t, int count4, const PairBatch& b) {
    static_assert(sizeof(ShearHistory) == 4 * sizeof(double));
    const __m256d zero = _mm256_setzero_pd();
    const __m256d one_bit = _mm256_castsi256_pd(_mm256_set1_epi64x(1));
    const __m256d negate = _mm256_set1_pd(-0.0);
    for (int q = 0; q < count4; q += 4) {
        __m256d force[4], owner_torque[4], partner_torque[4], spring[4];
        transpose(_mm256_loadu_pd(b.fx + q), _mm256_loadu_pd(b.fy + q), _mm256_loadu_pd(b.fz + q),
                  zero, force);
        transpose(_mm256_loadu_pd(b.tix + q), _mm256_loadu_pd(b.tiy + q),
                  _mm256_loadu_pd(b.tiz + q), zero, owner_torque);
        transpose(_mm256_loadu_pd(b.tjx + q), _mm256_loadu_pd(b.tjy + q),
                  _mm256_loadu_pd(b.tjz + q), zero, partner_torque);
        // The sliding flag as the bool's byte (1 or 0) in the low byte of the fourth double.
        const __m256d sliding = _mm256_and_pd(
            _mm256_cmp_pd(_mm256_loadu_pd(b.sliding + q), zero, _CMP_NEQ_UQ), one_bit);
        transpose(_mm256_loadu_pd(b.sx + q), _mm256_loadu_pd(b.sy + q), _mm256_loadu_pd(b.sz + q),
                  sliding, spring);
        for (int l = 0; l < 4; ++l) {
            const Index k = b.k[q + l];
            _mm256_storeu_pd(reinterpret_cast<double*>(history + k), spring[l]);
            state[k] = static_cast<std::uint8_t>(b.state[q + l]);
            const __m256d share = _mm256_xor_pd(force[l], negate);  // -f
            if constexpr (direct) {
                add3(share_f + 3 * static_cast<std::ptrdiff_t>(b.j[q + l]), share);
                add3(share_t + 3 * static_cast<std::ptrdiff_t>(b.j[q + l]), partner_torque[l]);
            } else {
                store3(share_f + 3 * static_cast<std::ptrdiff_t>(k), share);
                store3(share_t + 3 * static_cast<std::ptrdiff_t>(k), partner_torque[l]);
            }
            add3(f + 3 * static_cast<std::ptrdiff_t>(b.i[q + l]), force[l]);
            add3(t + 3 * static_cast<std::ptrdiff_t>(b.i[q + l]), owner_torque[l]);
        }
    }
}

}  // namespace gouge::avx2

#endif
