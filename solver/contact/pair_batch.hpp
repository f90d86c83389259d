#pragma once
// One batch of touching pairs in component arrays, and the SIMD loop that evaluates the contact
// law on all of them (branch-free; each lane does the arithmetic of the scalar law, so results do
// not depend on the batching or the vector width). Used by the pair loop of force_field.cpp and
// by the kernel microbenchmark (bench/pair_kernel.cpp).

#include "contact/hooke_cundall_strack.hpp"
#include "core/types.hpp"

#include <cmath>

namespace gouge {

// 128 pairs: on the paper scene 2-3 % faster than 64 (fewer batch ends;
// docs/results/benchmarks.md).
constexpr int pair_batch_size = 128;
// The SIMD loop runs over whole vectors: a batch's count is rounded up to this many lanes (8
// doubles, the widest vector), and the lanes past the count compute on whatever the arrays hold
// and are never read back. Without it the last few pairs of every batch take the scalar
// remainder loop, which with its roots and divisions costs as much as the vectors before it.
constexpr int pair_batch_lanes = 8;
static_assert(pair_batch_size % pair_batch_lanes == 0);

// Value-initialise (PairBatch b{}) so that the padding lanes start as zeros.
struct PairBatch {
    int count = 0;                                             // touching pairs in this batch
    alignas(64) Index k[pair_batch_size];                      // their pair indices, ascending
    alignas(64) Index i[pair_batch_size], j[pair_batch_size];  // their owners and partners
    // inputs
    alignas(64) double dx[pair_batch_size], dy[pair_batch_size], dz[pair_batch_size],
        ri[pair_batch_size], rj[pair_batch_size];
    alignas(64) double vx[pair_batch_size], vy[pair_batch_size], vz[pair_batch_size];  // v_i - v_j
    alignas(64) double wix[pair_batch_size], wiy[pair_batch_size], wiz[pair_batch_size],
        wjx[pair_batch_size], wjy[pair_batch_size], wjz[pair_batch_size];
    alignas(64) double kn[pair_batch_size], ks[pair_batch_size], mu_s[pair_batch_size],
        mu_d[pair_batch_size];
    // a dashpot's 2 gamma and the pair's reduced mass (gathered only when a material has one)
    alignas(64) double two_gamma[pair_batch_size], m_star[pair_batch_size];
    // contact history in, then out
    alignas(64) double sx[pair_batch_size], sy[pair_batch_size], sz[pair_batch_size],
        sliding[pair_batch_size];
    // outputs: state, force on i, torques on i and j (zeros for an open pair)
    alignas(64) double state[pair_batch_size];  // PairState as a number: apart 0, sticking 1,
                                                // slipping 2
    alignas(64) double fx[pair_batch_size], fy[pair_batch_size], fz[pair_batch_size];
    alignas(64) double tix[pair_batch_size], tiy[pair_batch_size], tiz[pair_batch_size],
        tjx[pair_batch_size], tjy[pair_batch_size], tjz[pair_batch_size];
};

// Forces and torques of the pairs [0, b.count), and their springs and sliding flags advanced.
// Template parameters: a run-time flag blocks vectorisation. Without a dashpot the normal force
// is kn delta exactly, as before dashpots existed.
template <bool radius_scaling, bool dashpot = false>
[[gnu::noinline]] inline void evaluate_batch(double dt, PairBatch& b) {
    const int lanes = (b.count + pair_batch_lanes - 1) / pair_batch_lanes * pair_batch_lanes;
#pragma omp simd
    for (int q = 0; q < lanes; ++q) {
        const double dx = b.dx[q], dy = b.dy[q], dz = b.dz[q];
        const double sum = b.ri[q] + b.rj[q];
        const double dist2 = dx * dx + dy * dy + dz * dz;
        const bool touching = dist2 < sum * sum;
        const double dist = std::sqrt(dist2);
        const double inv_dist = 1.0 / dist;
        const double nx = dx * inv_dist, ny = dy * inv_dist, nz = dz * inv_dist;
        // The contact point splits the centre line in the ratio of the radii:
        // it sits at x_i + a_i = x_j - a_j.
        const double inv_sum = 1.0 / sum;
        const double ci = b.ri[q] * inv_sum, cj = b.rj[q] * inv_sum;
        const double aix = ci * dx, aiy = ci * dy, aiz = ci * dz;
        const double ajx = cj * dx, ajy = cj * dy, ajz = cj * dz;
        const double wix = b.wix[q], wiy = b.wiy[q], wiz = b.wiz[q];
        const double wjx = b.wjx[q], wjy = b.wjy[q], wjz = b.wjz[q];
        // Relative velocity of the contact points: v_i + w_i x a_i - (v_j + w_j x (-a_j)).
        const double vrx = b.vx[q] + (wiy * aiz - wiz * aiy) + (wjy * ajz - wjz * ajy);
        const double vry = b.vy[q] + (wiz * aix - wix * aiz) + (wjz * ajx - wjx * ajz);
        const double vrz = b.vz[q] + (wix * aiy - wiy * aix) + (wjx * ajy - wjy * ajx);
        const double vn = nx * vrx + ny * vry + nz * vrz;
        const double vtx = vrx - nx * vn, vty = vry - ny * vn, vtz = vrz - nz * vn;
        const double scale = radius_scaling ? sum * 0.25 : 1.0;
        double sx = b.sx[q], sy = b.sy[q], sz = b.sz[q], sliding = b.sliding[q];
        double fn, ftx, fty, ftz;
        // v_n > 0 while i approaches j; the dashpot pushes against the approach.
        const double f_damp =
            dashpot ? dashpot_force(b.two_gamma[q], b.m_star[q], b.kn[q] * scale, vn) : -0.0;
        hooke_cundall_strack(b.kn[q], b.ks[q], b.mu_s[q], b.mu_d[q], nx, ny, nz, sum - dist, vtx,
                             vty, vtz, dt, scale, f_damp, sx, sy, sz, sliding, fn, ftx, fty, ftz);
        // An open contact forgets its spring and exerts nothing.
        b.state[q] = touching ? (sliding != 0.0 ? 2.0 : 1.0) : 0.0;
        b.sx[q] = touching ? sx : 0.0;
        b.sy[q] = touching ? sy : 0.0;
        b.sz[q] = touching ? sz : 0.0;
        b.sliding[q] = touching ? sliding : 0.0;
        b.fx[q] = touching ? -fn * nx + ftx : 0.0;
        b.fy[q] = touching ? -fn * ny + fty : 0.0;
        b.fz[q] = touching ? -fn * nz + ftz : 0.0;
        b.tix[q] = touching ? aiy * ftz - aiz * fty : 0.0;
        b.tiy[q] = touching ? aiz * ftx - aix * ftz : 0.0;
        b.tiz[q] = touching ? aix * fty - aiy * ftx : 0.0;
        b.tjx[q] = touching ? ajy * ftz - ajz * fty : 0.0;
        b.tjy[q] = touching ? ajz * ftx - ajx * ftz : 0.0;
        b.tjz[q] = touching ? ajx * fty - ajy * ftx : 0.0;
    }
}

}  // namespace gouge
