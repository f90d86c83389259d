// The contact kernel alone on warm data: evaluate_batch (the Hooke + Cundall-Strack law with its
// contact geometry, exactly as the pair loop runs it) on one batch of 64 touching pairs that stays
// in L1, against what this core can do at all: the throughput of division, square root and
// multiply + add in the same kind of SIMD loop. For the roofline of docs/results/profile.md.
//
// usage: bench_pair_kernel [--repeats N]   (N batches per timing, default 200000)

#include "contact/pair_batch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace gouge;

namespace {

// Arithmetic of one pair in evaluate_batch + hooke_cundall_strack, counted from the code
// (selects and comparisons not counted): 54 in the geometry, 52 in the law, 24 for the force
// and the two torques; and the long-latency operations: 4 divisions, 3 square roots.
constexpr double flops_per_pair = 130, divisions_per_pair = 4, roots_per_pair = 3;

// A batch of touching pairs with values like the paper scene's: radii U[0.35, 0.55], overlaps
// up to 1e-3, relative velocities ~1e-3, spins ~1e-2, springs ~1e-6, about a tenth sliding.
PairBatch realistic_batch(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.35, 0.55), o(1e-5, 1e-3);
    PairBatch b;
    b.count = pair_batch_size;
    for (int q = 0; q < pair_batch_size; ++q) {
        double nx = u(rng), ny = u(rng), nz = u(rng);
        const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
        nx /= len, ny /= len, nz /= len;
        b.ri[q] = r(rng), b.rj[q] = r(rng);
        const double dist = b.ri[q] + b.rj[q] - o(rng);
        b.dx[q] = nx * dist, b.dy[q] = ny * dist, b.dz[q] = nz * dist;
        b.vx[q] = 1e-3 * u(rng), b.vy[q] = 1e-3 * u(rng), b.vz[q] = 1e-3 * u(rng);
        b.wix[q] = 1e-2 * u(rng), b.wiy[q] = 1e-2 * u(rng), b.wiz[q] = 1e-2 * u(rng);
        b.wjx[q] = 1e-2 * u(rng), b.wjy[q] = 1e-2 * u(rng), b.wjz[q] = 1e-2 * u(rng);
        b.kn[q] = b.ks[q] = 5.954e7;
        b.mu_s[q] = b.mu_d[q] = 0.4;
        b.sx[q] = 1e-6 * u(rng), b.sy[q] = 1e-6 * u(rng), b.sz[q] = 1e-6 * u(rng);
        b.sliding[q] = q % 10 == 0 ? 1.0 : 0.0;
    }
    return b;
}

template <class F> double seconds_of(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Median of five timings of f, in ns per element for `elements` elements per call.
template <class F> double ns_per(F&& f, double elements) {
    std::vector<double> t;
    for (int k = 0; k < 5; ++k) t.push_back(seconds_of(f));
    std::sort(t.begin(), t.end());
    return t[2] * 1e9 / elements;
}

}  // namespace

int main(int argc, char** argv) {
    long repeats = 200000;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--repeats" && a + 1 < argc) {
            repeats = std::stol(argv[++a]);
        } else {
            std::fprintf(stderr, "usage: bench_pair_kernel [--repeats N]\n");
            return arg == "--help" || arg == "-h" ? 0 : 2;
        }
    }
    const double n = static_cast<double>(repeats) * pair_batch_size;

    PairBatch b = realistic_batch(7);
    const PairBatch fresh = b;
    double sink = 0;
    const double t_pair = ns_per(
        [&] {
            for (long r = 0; r < repeats; ++r) {
                if (r % 1000 == 0) b = fresh;  // keep the springs at their size
                evaluate_batch<false>(1.5e-5, b);
            }
            sink += b.fx[0];
        },
        n);

    // The same loop shape with one operation each; every element is its own dependency chain, and
    // the batches follow each other (the compiler may not interchange the loops).
    alignas(64) double x[pair_batch_size], y[pair_batch_size];
    for (int q = 0; q < pair_batch_size; ++q) x[q] = 1.0 + q * 1e-3, y[q] = 0.5;
    auto chain = [&](auto op) {
        return ns_per(
            [&] {
                for (long r = 0; r < repeats; ++r) {
#pragma omp simd
                    for (int q = 0; q < pair_batch_size; ++q) y[q] = op(x[q], y[q]);
                    asm volatile("" : : "r"(y) : "memory");  // one batch after the other
                }
                sink += y[0];
            },
            n);
    };
    const double t_div = chain([](double a, double c) { return a / (1.0 + c); });
    const double t_sqrt = chain([](double a, double c) { return std::sqrt(a + c); });
    const double t_fma = chain([](double a, double c) { return c * 0.999 + a * 1e-3; });
    // Streaming bandwidth over a working set the size of the paper scene's step (particle arrays
    // and pair arrays together, ~3 MB: beyond this core's L2 on some machines, inside it on
    // others): read one array, write another, as the step's passes do.
    const size_t words = 3u << 17;  // 2 x 1.5 MB
    std::vector<double> src(words, 1.0), dst(words, 0.0);
    const long sweeps = std::max<long>(1, repeats / 1000);
    const double t_byte = ns_per(
                              [&] {
                                  for (long r = 0; r < sweeps; ++r) {
#pragma omp simd
                                      for (size_t k = 0; k < words; ++k)
                                          dst[k] = src[k] * 0.5 + dst[k];
                                      asm volatile("" : : "r"(dst.data()) : "memory");
                                  }
                                  sink += dst[1];
                              },
                              static_cast<double>(sweeps) * words) /
                          24.0;  // per element: 8 bytes read from src, 8 read and 8 written in dst
    // a / (1 + c): one division and one addition; sqrt(a + c): one root, one addition;
    // c * 0.999 + a * 1e-3: four flops (no contraction: -ffp-contract=off).
    const double bound_long = divisions_per_pair * t_div + roots_per_pair * t_sqrt;
    const double bound_flops = flops_per_pair / 4.0 * t_fma;

    std::printf("evaluate_batch on warm data: %.2f ns per pair (%.3g pairs/s, %.2f GFLOP/s)\n",
                t_pair, 1e9 / t_pair, flops_per_pair / t_pair);
    std::printf("this core, same SIMD loop shape: division %.3f ns, square root %.3f ns, "
                "4 flops (2 mul + 2 add) %.3f ns per element (%.2f GFLOP/s)\n",
                t_div, t_sqrt, t_fma, 4.0 / t_fma);
    std::printf("bounds per pair: %g div + %g sqrt = %.2f ns; %g flops at that rate = %.2f ns\n",
                divisions_per_pair, roots_per_pair, bound_long, flops_per_pair, bound_flops);
    std::printf("evaluate_batch runs at %.0f %% of its division/root bound, %.0f %% of its "
                "flop bound (the two partly overlap)\n",
                100 * bound_long / t_pair, 100 * bound_flops / t_pair);
    std::printf("streaming over 3 MB (read, read + write): %.1f GB/s\n", 1.0 / t_byte);
    if (sink == 12345.678) std::printf("%g\n", sink);  // keeps the loops
    return 0;
}
