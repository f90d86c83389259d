// Conservation in many-body systems: Newton's third law and momentum in a periodic frictional
// gas, energy drift of a frictionless elastic gas per integrator, determinism across threads and
// between the fused and the unfused step loop.

#include "scene/lattice_gas.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>

using namespace gouge;
using namespace gouge::test;

namespace {

// A dense packing: spheres with radii U[0.35, 0.55] on a lattice of spacing 1, so that about a
// third of the neighbour pairs overlap, confined by Z and Y walls, periodic in X. The stiffness
// is soft (1e5) so that the initial overlaps of up to 0.1 drive a lively, persistent contact
// network: a hard test of the force loop and the history, not of the paper's numbers.
Simulation dense_packing(int nx, int ny, std::uint64_t seed = 7, double k = 1e5) {
    Simulation s = soft_lattice(nx, ny, seed, 0.5, 1.0, 0.55, k);
    y_walls(s.ff, 0.0, ny, k);
    return s;
}

TEST(Conservation, NewtonsThirdLawAndMomentumInAPeriodicFrictionalGas) {
    Simulation s = dense_packing(20, 8);
    s.prepare();
    const Vec3 p0 = (s.p.v.array().rowwise() * s.p.mass.transpose().array()).rowwise().sum();
    long touching_steps = 0;
    for (int k = 0; k < 5000; ++k) {
        s.advance(1);
        double fsum = 0, fabs = 0;
        for (Index i = 0; i < s.p.size(); ++i) {
            fsum += s.p.f(0, i);
            fabs += std::abs(s.p.f(0, i));
        }
        if (fabs > 0) ++touching_steps;
        ASSERT_LE(std::abs(fsum), 1e-9 * fabs + 1e-300) << "step " << k;
    }
    EXPECT_EQ(touching_steps, 5000);                    // contacts at every step
    EXPECT_GT(s.series.column("slipping").back(), 10);  // and friction at work
    const Vec3 p1 = (s.p.v.array().rowwise() * s.p.mass.transpose().array()).rowwise().sum();
    const double scale = (s.p.v.cwiseAbs().array().rowwise() * s.p.mass.transpose().array()).sum();
    EXPECT_NEAR(p1[0], p0[0], 1e-11 * scale);  // X: periodic, no wall pushes along X
}

double total_energy(const Simulation& s) {
    return free_kinetic_energy(s.p) + elastic_energy(s.p, s.ff, s.bonds, s.pairs);
}

// Largest relative deviation of E over n steps of a frictionless elastic gas (VV: E(t) at whole
// steps; symplectic Euler: the kinetic energy of the half-step velocities, so a larger bound).
double energy_drift(Integrator integ, double dt, int steps) {
    Simulation s = dense_packing(12, 6, 11);
    s.dt = dt;
    for (auto& m : s.ff.material) m.ks = 0, m.mu_static = m.mu_dynamic = 0;
    s.integrator = integ;
    s.prepare();
    const double e0 = total_energy(s);
    double worst = 0;
    for (int k = 0; k < steps / 100; ++k) {
        s.advance(100);
        worst = std::max(worst, std::abs(total_energy(s) - e0) / e0);
    }
    return worst;
}

TEST(Conservation, EnergyDriftOfAFrictionlessGasIsBoundedPerIntegrator) {
    // Bounds from docs/results/validation.md (bench/energy_drift charts them against dt).
    // dt = 1e-4 is 0.075 sqrt(m/k) of the smallest sphere here, the paper's ratio 0.27 / 3.6.
    const double vv = energy_drift(Integrator::velocity_verlet, 1e-4, 100000);
    const double se = energy_drift(Integrator::symplectic_euler, 1e-4, 100000);
    std::cout << "largest |E - E0| / E0 over 1e5 steps at dt = 1e-4: velocity Verlet " << vv
              << ", symplectic Euler " << se << "\n";
    EXPECT_LT(vv, 3e-3);
    EXPECT_LT(se, 1e-2);
    // Velocity Verlet converges: a quarter of the step, well under a quarter of the error
    // (second order gives 1/16; contact onsets between steps make it noisy).
    const double coarse = energy_drift(Integrator::velocity_verlet, 2e-4, 5000);
    const double fine = energy_drift(Integrator::velocity_verlet, 5e-5, 20000);
    EXPECT_LT(fine, coarse / 4);
}

TEST(Determinism, OneThreadAndTwoThreadsGiveTheSameBits) {
    auto run = [](int threads) {
        omp_set_num_threads(threads);
        Simulation s = dense_packing(40, 20, 3);  // 3200 particles
        s.prepare();
        s.advance(3000);
        return s;
    };
    const Simulation a = run(1);
    const Simulation b = run(2);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_GT(a.pairs.builds, 1);
    EXPECT_TRUE(bitwise_equal(a.p.x, b.p.x));
    EXPECT_TRUE(bitwise_equal(a.p.v, b.p.v));
    EXPECT_TRUE(bitwise_equal(a.p.w, b.p.w));
    EXPECT_TRUE(bitwise_equal(a.p.f, b.p.f));
    ASSERT_EQ(a.series.rows(), b.series.rows());
    for (size_t c = 0; c < a.series.columns.size(); ++c) {
        for (size_t r = 0; r < a.series.rows(); ++r) {
            if (!std::isnan(a.series.columns[c][r])) {
                ASSERT_EQ(a.series.columns[c][r], b.series.columns[c][r]) << a.series.names[c];
            }
        }
    }
}

// One thread sums the partner shares as it evaluates the pairs; several store them per pair and
// sum them after a barrier. Switching between the two in the middle of a run (the per-pair shares
// of pairs that opened meanwhile were never zeroed) must not change a bit; and an open pair keeps
// no history, although the evaluation skips open pairs.
TEST(Determinism, SwitchingThreadCountsMidRunGivesTheSameBits) {
    omp_set_num_threads(1);
    Simulation straight = dense_packing(40, 20, 5);
    straight.prepare();
    straight.advance(4500);
    Simulation switched = dense_packing(40, 20, 5);
    switched.prepare();
    for (const auto& [threads, steps] : {std::pair{2, 1500}, {1, 1500}, {2, 1499}}) {
        omp_set_num_threads(threads);
        switched.advance(steps);
    }
    const Mat3X evaluated_at = switched.p.x;  // the last step's forces and history are from here
    switched.advance(1);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_GT(straight.pairs.builds, 1);
    EXPECT_TRUE(bitwise_equal(straight.p.x, switched.p.x));
    EXPECT_TRUE(bitwise_equal(straight.p.w, switched.p.w));
    EXPECT_TRUE(bitwise_equal(straight.p.f, switched.p.f));
    Index open = 0, touching = 0;
    for (Index k = 0; k < switched.pairs.pair_count(); ++k) {
        const Index i = switched.pairs.owner[k], j = switched.pairs.partner[k];
        Vec3 d = evaluated_at.col(j) - evaluated_at.col(i);
        d[0] += switched.pairs.shift_x[k];
        const double reach = switched.p.radius[i] + switched.p.radius[j];
        if (d.squaredNorm() < reach * reach) {
            touching += switched.pairs.history[k].spring != Vec3::Zero();
            continue;
        }
        ++open;
        ASSERT_EQ(switched.pairs.history[k].spring, Vec3::Zero()) << "open pair " << k;
        ASSERT_FALSE(switched.pairs.history[k].sliding) << "open pair " << k;
    }
    EXPECT_GT(open, 1000);     // the test sees open pairs
    EXPECT_GT(touching, 100);  // and springs in play
}

// The step loop fuses forces, the sample, kick, drift and the rebuild check into one parallel
// region; run one after the other, the stages must give the same bits, with a driven boundary
// and a servo in play, whether every step is sampled or none. The samples agree too.
TEST(Determinism, FusedAndUnfusedStepsGiveTheSameBits) {
    auto run = [](std::int64_t sample_every, bool fuse) {
        Simulation s = sheared_packing(16, 8, 11);
        s.sets[0].axis[1].servo = Servo{50.0, -1.0, 1e-3, 0.5};
        s.sample_every = sample_every;
        s.fuse_steps = fuse;
        s.prepare();
        s.advance(2500);
        return s;
    };
    const Simulation unfused = run(1, false);     // every step sampled, stages one by one
    const Simulation sampled = run(1, true);      // every step sampled, fused
    const Simulation fused = run(1000000, true);  // only step 0 sampled
    ASSERT_EQ(sampled.series.columns.size(), unfused.series.columns.size());
    for (size_t c = 0; c < unfused.series.columns.size(); ++c) {
        ASSERT_GE(unfused.series.columns[c].size(), 2500u);
        ASSERT_EQ(sampled.series.columns[c].size(), unfused.series.columns[c].size());
        for (size_t r = 0; r < unfused.series.columns[c].size(); ++r)
            ASSERT_EQ(std::bit_cast<std::uint64_t>(sampled.series.columns[c][r]),
                      std::bit_cast<std::uint64_t>(unfused.series.columns[c][r]))
                << "column " << c << " sample " << r;
    }
    EXPECT_TRUE(bitwise_equal(unfused.p.x, sampled.p.x));
    EXPECT_TRUE(bitwise_equal(unfused.p.v, sampled.p.v));
    EXPECT_GT(fused.pairs.builds, 1);
    EXPECT_GT(std::abs(fused.sets[0].axis[1].servo->offset), 0.0);
    EXPECT_TRUE(bitwise_equal(unfused.p.x, fused.p.x));
    EXPECT_TRUE(bitwise_equal(unfused.p.v, fused.p.v));
    EXPECT_TRUE(bitwise_equal(unfused.p.w, fused.p.w));
    ASSERT_EQ(unfused.pairs.pair_count(), fused.pairs.pair_count());
    for (Index k = 0; k < fused.pairs.pair_count(); ++k) {
        ASSERT_EQ(unfused.pairs.history[k].spring, fused.pairs.history[k].spring) << "pair " << k;
        ASSERT_EQ(unfused.pairs.history[k].sliding, fused.pairs.history[k].sliding);
    }
    EXPECT_EQ(unfused.sets[0].axis[1].servo->offset, fused.sets[0].axis[1].servo->offset);
}

}  // namespace
