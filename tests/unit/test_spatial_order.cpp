// The memory order of particles: X slabs of cells (X slowest), every per-particle array moved
// together, and two contiguous halves (the two threads' shares) sharing few pairs.

#include "neighbor/pair_list.hpp"
#include "neighbor/spatial_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

using namespace gouge;

namespace {

// A loose random gas in a box shaped like the paper's layer: long periodic X, thin Z.
Particles paper_shaped_gas(Index n, double lx, double ly, double lz) {
    Particles p;
    p.resize(n);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    for (Index i = 0; i < n; ++i) {
        p.id[i] = 1000 + i;
        p.x.col(i) = Vec3(lx * u(rng) - 3.0, ly * u(rng), lz * u(rng));  // some x below 0
        p.radius[i] = 0.35 + 0.2 * u(rng);
        p.mass[i] = p.radius[i];  // a per-particle value to follow
    }
    return p;
}

TEST(SpatialOrder, IsXSlabsOfCellsThenYThenZ) {
    const double lx = 70, ly = 14, lz = 5.46, cell = 1.1;
    const Particles p = paper_shaped_gas(3000, lx, ly, lz);
    const std::vector<Index> order = spatial_order(p, Box{true, lx}, cell);
    ASSERT_EQ(order.size(), 3000u);
    double y_low = p.x(1, 0), z_low = p.x(2, 0);  // Y and Z cells count from the lowest grain
    for (Index i = 0; i < p.size(); ++i)
        y_low = std::min(y_low, p.x(1, i)), z_low = std::min(z_low, p.x(2, i));
    auto cell_of = [&](Index i) {
        const double x = p.x(0, i) - lx * std::floor(p.x(0, i) / lx);  // wrapped into [0, lx)
        return std::array<long, 3>{static_cast<long>(x / cell),
                                   static_cast<long>((p.x(1, i) - y_low) / cell),
                                   static_cast<long>((p.x(2, i) - z_low) / cell)};
    };
    for (size_t k = 1; k < order.size(); ++k)
        ASSERT_LE(cell_of(order[k - 1]), cell_of(order[k])) << "at place " << k;  // lexicographic
    // The first and last places hold the lowest and highest X slab.
    EXPECT_EQ(cell_of(order.front())[0], 0);
    EXPECT_EQ(cell_of(order.back())[0], static_cast<long>(lx / cell));
}

TEST(SpatialOrder, PermuteMovesEveryArrayTogether) {
    Particles p = paper_shaped_gas(500, 20, 8, 5);
    // Every per-particle array gets values of its own, so a missed one cannot go unseen.
    for (Index i = 0; i < p.size(); ++i) {
        p.v.col(i) = Vec3(i, 2.0 * i, 3.0 * i);
        p.w.col(i) = Vec3(-1.0 * i, -2.0 * i, -3.0 * i);
        p.f.col(i) = Vec3(i + 0.5, i + 0.25, i + 0.125);
        p.torque.col(i) = Vec3(i - 0.5, i - 0.25, i - 0.125);
        p.inv_mass[i] = 1.0 / (1.0 + i);
        p.inv_inertia[i] = 2.0 / (1.0 + i);
        p.group[i] = Group{static_cast<Kind>(i % kind_count), static_cast<Block>(i % 3)};
    }
    const Particles before = p;
    const std::vector<Index> order = spatial_order(p, Box{true, 20}, 1.1);
    permute(p, order);
    Index moved = 0;
    for (Index k = 0; k < p.size(); ++k) {
        const Index from = order[k];
        moved += from != k;
        EXPECT_EQ(p.id[k], before.id[from]);
        EXPECT_EQ(p.x.col(k), before.x.col(from));
        EXPECT_EQ(p.v.col(k), before.v.col(from));
        EXPECT_EQ(p.w.col(k), before.w.col(from));
        EXPECT_EQ(p.f.col(k), before.f.col(from));
        EXPECT_EQ(p.torque.col(k), before.torque.col(from));
        EXPECT_EQ(p.radius[k], before.radius[from]);
        EXPECT_EQ(p.mass[k], before.mass[from]);
        EXPECT_EQ(p.inv_mass[k], before.inv_mass[from]);
        EXPECT_EQ(p.inv_inertia[k], before.inv_inertia[from]);
        EXPECT_TRUE(p.group[k] == before.group[from]);
    }
    EXPECT_GT(moved, p.size() / 2);  // a random gas is far from sorted: the test moves things
}

TEST(SpatialOrder, TwoContiguousHalvesShareFewPairs) {
    // A thread owns a contiguous half of the particles. Pairs with one particle in each half
    // move cache lines between the cores every step; X slabs keep them at the two slab faces.
    // Measured 1.5 %; sorted Y-slowest (one large X-Z face), the same gas shares 3.5 %.
    const double lx = 70, ly = 14, lz = 5.46;
    Particles p = paper_shaped_gas(6000, lx, ly, lz);
    const Box box{true, lx};
    sort_spatially(p, box, 1.1);
    PairList list;
    build_pair_list(p, p.x, box, 0.1, PairExclusions{}, PairList{}, list);
    const Index half = p.size() / 2;
    Index crossing = 0;
    for (Index i = 0; i < half; ++i)
        for (Index k = list.owner_begin(i); k < list.owner_end(i); ++k)
            crossing += list.partner[k] >= half;
    ASSERT_GT(list.pair_count(), 1000);
    EXPECT_LT(static_cast<double>(crossing) / list.pair_count(), 0.02)
        << crossing << " of " << list.pair_count() << " pairs cross between the halves";
}

}  // namespace
