// The half Verlet list against brute force, periodic images, and contact history carried across
// rebuilds and the periodic seam.

#include "neighbor/pair_list.hpp"
#include "scene/lattice_gas.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

using namespace gouge;
using namespace gouge::test;

namespace {

TEST(PairList, HoldsExactlyThePairsWithinReachIncludingPeriodicImages) {
    Particles p;
    const Index n = 600;
    p.resize(n);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    const double lx = 12.0;
    for (Index i = 0; i < n; ++i) {
        p.id[i] = i;
        p.x.col(i) = Vec3(lx * u(rng), 6 * u(rng), 4 * u(rng));
        p.radius[i] = 0.35 + 0.2 * u(rng);
    }
    const Box box{true, lx};
    const double skin = 0.15;
    PairList list;
    build_pair_list(p, p.x, box, skin, PairExclusions{}, PairList{}, list);
    std::set<std::pair<Index, Index>> expected;
    for (Index i = 0; i < n; ++i)
        for (Index j = i + 1; j < n; ++j) {
            Vec3 d = p.x.col(j) - p.x.col(i);
            d[0] -= lx * std::round(d[0] / lx);
            if (d.norm() < p.radius[i] + p.radius[j] + skin) expected.insert({i, j});
        }
    std::set<std::pair<Index, Index>> got;
    for (Index i = 0; i < n; ++i)
        for (Index k = list.owner_begin(i); k < list.owner_end(i); ++k) {
            got.insert({i, list.partner[k]});
            Vec3 d = p.x.col(list.partner[k]) - p.x.col(i);
            d[0] += list.shift_x[k];
            EXPECT_LT(std::abs(d[0]), lx / 2);  // the shift picks the nearest image
        }
    EXPECT_EQ(got, expected);
    EXPECT_EQ(list.pair_count(), static_cast<Index>(expected.size()));
    // The reverse index lists every pair once under its partner.
    Index reverse = 0;
    for (Index j = 0; j < n; ++j)
        for (Index r = list.reverse_start[j]; r < list.reverse_start[j + 1]; ++r, ++reverse)
            EXPECT_EQ(list.partner[list.reverse_pair[r]], j);
    EXPECT_EQ(reverse, list.pair_count());
}

// A chain much longer than 1024 cutoffs (the million-particle tiles are): the grid keeps cells
// one cutoff wide, within ~4 per particle in all, and still finds exactly each particle's two
// neighbours, across the periodic seam too. (Built with at most 1024 cells per axis, such a box
// put many cutoffs into each cell: the build grew far faster than n; bench_throughput --tile.)
TEST(PairList, ALongPeriodicChainFindsExactlyItsNeighboursWithCellsOneCutoffWide) {
    Particles p;
    const Index n = 20000;
    p.resize(n);
    const double spacing = 1.0, lx = n * spacing;
    for (Index i = 0; i < n; ++i) {
        p.id[i] = i;
        p.x.col(i) = Vec3((i + 0.5) * spacing, 0.5, 0.5);
        p.radius[i] = 0.45;
    }
    PairList list;
    build_pair_list(p, p.x, Box{true, lx}, 0.2, PairExclusions{}, PairList{}, list);
    ASSERT_EQ(list.pair_count(), n);  // i with i + 1, and the seam pair (0, n - 1)
    for (Index i = 0; i + 1 < n; ++i) {
        ASSERT_EQ(list.owner_end(i) - list.owner_begin(i), i == 0 ? 2 : 1) << i;
        EXPECT_EQ(list.partner[list.owner_begin(i)], i + 1) << i;
    }
    EXPECT_EQ(list.partner[list.owner_begin(0) + 1], n - 1);
    EXPECT_EQ(list.shift_x[list.owner_begin(0) + 1], -lx);
}

TEST(PairList, RefusesABoxTooShortForThreeCells) {
    Particles p;
    p.resize(2);
    p.radius.setConstant(0.5);
    p.x.col(1) = Vec3(1, 0, 0);
    PairList list;
    EXPECT_THROW(build_pair_list(p, p.x, Box{true, 2.0}, 0.1, {}, {}, list), ConfigError);
}

// A sheared frictional packing run twice, once with the automatic rebuilds and once with a
// rebuild forced at every step: the contact history survives rebuilds, so the bits agree.
TEST(PairList, ContactHistorySurvivesForcedRebuilds) {
    auto packing = [] {
        LatticeGasSpec spec;
        spec.nx = 16;
        spec.ny = 6;
        spec.nz = 4;
        spec.spacing = 1.0;
        spec.speed = 0.5;
        spec.spin = 1.0;
        Simulation s = make_sim(lattice_gas(spec), 1e-4, true, 16.0);
        for (auto& m : s.ff.material) m.kn = m.ks = 1e5;
        z_walls(s.ff, 4.1, 1e5);
        y_walls(s.ff, 0, 6, 1e5);
        s.prepare();
        return s;
    };
    Simulation a = packing(), b = packing();
    for (int k = 0; k < 400; ++k) {
        a.advance(1);
        b.advance(1);
        b.rebuild_pairs();
    }
    EXPECT_GT(b.pairs.builds, 400);
    EXPECT_LT(a.pairs.builds, 50);
    EXPECT_GT(a.series.column("sticking").back(), 10);  // contacts with history exist
    EXPECT_TRUE(bitwise_equal(a.p.x, b.p.x));
    EXPECT_TRUE(bitwise_equal(a.p.w, b.p.w));
}

// Two gouge spheres in sliding, rolling contact: once in the middle of the box, once straddling
// the periodic seam. The relative motion is the same to round-off.
TEST(PairList, ContactAcrossThePeriodicSeamBehavesAsInTheInterior) {
    auto pair_at = [](double x0) {
        const double lx = 10.0;
        Simulation s =
            make_sim(spheres({{1, Vec3(x0, 0, 0), 0.5, Vec3(0, 0.3, 0), Vec3(0, 0, 1)},
                              {2, Vec3(x0 + 0.95 - 1e-5, 0, 0), 0.45, Vec3(0, -0.3, 0)}}),
                     1e-6, true, lx);
        s.prepare();
        s.advance(40);
        Vec3 d = s.p.x.col(1) - s.p.x.col(0);
        d[0] -= lx * std::round(d[0] / lx);
        return std::make_tuple(d, Vec3(s.p.v.col(0)), Vec3(s.p.w.col(1)), s.pairs.history);
    };
    const auto [d_in, v_in, w_in, h_in] = pair_at(4.0);
    const auto [d_seam, v_seam, w_seam, h_seam] = pair_at(9.6);  // partner wraps to x ~ 0.6
    EXPECT_NEAR((d_in - d_seam).norm(), 0.0, 1e-12);
    EXPECT_NEAR((v_in - v_seam).norm(), 0.0, 1e-10);
    EXPECT_NEAR((w_in - w_seam).norm(), 0.0, 1e-8);
    ASSERT_EQ(h_in.size(), 1u);
    ASSERT_EQ(h_seam.size(), 1u);
    EXPECT_GT(h_in[0].spring.norm(), 0.0);
    EXPECT_NEAR((h_in[0].spring - h_seam[0].spring).norm(), 0.0, 1e-14);
}

}  // namespace
