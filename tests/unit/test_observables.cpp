// Observables against their definitions: the gouge kinetic energy and its bulk (without the
// largest few particle contributions) on hand-made particles whose energies are known exactly;
// the contact counts of a sheared packing with blocks against a plain count over the pairs.
#include "observe/observables.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace gouge {
namespace {

// n gouge spheres of mass 2 and radius 0.5 at rest, and one block particle.
Particles resting(Index n) {
    Particles p;
    p.resize(n + 1);
    for (Index i = 0; i <= n; ++i) {
        p.id[i] = i;
        p.radius[i] = 0.5;
        p.mass[i] = 2.0;
        p.inv_mass[i] = 0.5;
    }
    p.group[n].kind = Kind::hcp;
    return p;
}

TEST(KineticEnergy, TheBulkLeavesOutTheFiveLargestContributionsAndNothingElse) {
    Particles p = resting(20);
    // Particle k (k < 20) moves at speed 0.1 (k + 1) in X: K_k = (0.1 (k + 1))^2.
    for (Index k = 0; k < 20; ++k) p.v(0, k) = 0.1 * static_cast<double>(k + 1);
    p.v(1, 20) = 100.0;  // the block particle: not gouge, in neither sum
    // A spinning rattler: I = 0.4 m r^2 = 0.2, w = 50: K = 0.5 * 0.2 * 2500 = 250.
    p.w(2, 3) = 50.0;
    double all = 250.0, bulk = 0.0;
    for (Index k = 0; k < 20; ++k) {
        const double kk = 0.01 * static_cast<double>((k + 1) * (k + 1));
        all += kk;
        // left out: the rattler (3) and the four fastest (19, 18, 17, 16)
        if (k != 3 && k < 16) bulk += kk;
    }
    EXPECT_NEAR(gouge_kinetic_energy(p), all, 1e-12 * all);
    EXPECT_NEAR(gouge_kinetic_energy_bulk(p), bulk, 1e-12 * bulk);
}

TEST(KineticEnergy, EqualContributionsLeaveOutExactlyFiveAndFewerParticlesLeaveNothing) {
    Particles p = resting(8);
    for (Index k = 0; k < 8; ++k) p.v(1, k) = 1.0;  // K = 1 each
    EXPECT_EQ(gouge_kinetic_energy(p), 8.0);
    EXPECT_EQ(gouge_kinetic_energy_bulk(p), 3.0);
    Particles few = resting(4);
    for (Index k = 0; k < 4; ++k) few.v(1, k) = 1.0;
    EXPECT_EQ(gouge_kinetic_energy_bulk(few), 0.0);
    EXPECT_EQ(gouge_kinetic_energy_bulk(resting(10)), 0.0);
}

TEST(ContactCounts, TouchingPairsAndTheSlippingAndStickingOnesWithGougeAsDefined) {
    Simulation s = test::sheared_packing(8, 4);
    for (Index i = 0; i < s.p.size(); ++i)  // a block layer at the bottom
        if (s.p.x(1, i) < 2.0) s.p.group[i].kind = Kind::hcp;
    for (auto& m : s.ff.material) m = s.ff.material[0];
    s.prepare();
    s.advance(200);
    double contacts = 0, slipping = 0, sticking = 0;
    for (Index i = 0; i < s.p.size(); ++i)
        for (Index k = s.pairs.owner_begin(i); k < s.pairs.owner_end(i); ++k) {
            const PairState st = s.ws.pair_state[k];
            if (st == PairState::apart) continue;
            contacts += 1;
            if (s.p.group[i].kind != Kind::gouge &&
                s.p.group[s.pairs.partner[k]].kind != Kind::gouge)
                continue;
            (st == PairState::slipping ? slipping : sticking) += 1;
        }
    const auto names = observable_names();
    const auto row = sample_observables(s.time(), s.step, s.p, s.pairs, s.ws, s.sets, s.observe);
    const auto at = [&](const char* name) {
        return row[std::find(names.begin(), names.end(), name) - names.begin()];
    };
    EXPECT_GT(contacts, sticking + slipping);  // block-block contacts are counted as contacts only
    EXPECT_GT(sticking, 0);
    EXPECT_EQ(at("contacts"), contacts);
    EXPECT_EQ(at("slipping"), slipping);
    EXPECT_EQ(at("sticking"), sticking);
    EXPECT_EQ(at("kinetic_energy"), gouge_kinetic_energy(s.p));
}

TEST(KineticEnergy, TheBulkIsAColumnOfTheSeries) {
    const auto names = observable_names();
    EXPECT_NE(std::find(names.begin(), names.end(), "kinetic_energy_bulk"), names.end());
}

}  // namespace
}  // namespace gouge
