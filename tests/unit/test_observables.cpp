// Observables against their definitions: the gouge kinetic energy and its bulk (without the
// largest few particle contributions) on hand-made particles whose energies are known exactly;
// the contact counts of a sheared packing with blocks against a plain count over the pairs.
#include "observe/contact_groups.hpp"
#include "observe/observables.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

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

// Particles 0, 1 gouge; 2 hcp; 3 roughness. Pairs (owner < partner) with hand-set states, their
// material rows those of their kinds:
//   0-1 slipping, 0-2 sticking, 0-3 slipping, 1-2 unknown (counts as sticking), 1-3 apart,
//   2-3 slipping (no gouge: in no group).
TEST(ContactGroups, HandSetPairStatesGiveTheirCountsPerGroup) {
    const Kind kind[] = {Kind::gouge, Kind::gouge, Kind::hcp, Kind::roughness};
    PairList pairs;
    pairs.start = {0, 3, 5, 6, 6};
    pairs.partner = {1, 2, 3, 2, 3, 3};
    pairs.owner = {0, 0, 0, 1, 1, 2};
    for (size_t k = 0; k < pairs.partner.size(); ++k)
        pairs.material.push_back(material_row(kind[pairs.owner[k]], kind[pairs.partner[k]]));
    ForceWorkspace ws;
    ws.pair_state = {PairState::slipping, PairState::sticking, PairState::slipping,
                     PairState::unknown,  PairState::apart,    PairState::slipping};
    const ContactCounts counts = count_contacts(pairs, ws);
    const ContactGroupCounts c = counts.groups();
    const auto group = [&](ContactGroup g) { return c[static_cast<int>(g)]; };
    EXPECT_EQ(group(ContactGroup::gouge_gouge).slipping, 1);
    EXPECT_EQ(group(ContactGroup::gouge_gouge).sticking, 0);
    EXPECT_TRUE(std::isnan(group(ContactGroup::gouge_gouge).ratio()));
    EXPECT_EQ(group(ContactGroup::gouge_hcp).slipping, 0);
    EXPECT_EQ(group(ContactGroup::gouge_hcp).sticking, 2);
    EXPECT_EQ(group(ContactGroup::gouge_hcp).ratio(), 0.0);
    EXPECT_EQ(group(ContactGroup::gouge_roughness).slipping, 1);
    EXPECT_EQ(group(ContactGroup::gouge_roughness).sticking, 0);
    EXPECT_EQ(group(ContactGroup::gouge_block).slipping, 1);
    EXPECT_EQ(group(ContactGroup::gouge_block).sticking, 2);
    EXPECT_EQ(group(ContactGroup::gouge_block).ratio(), 0.5);
    EXPECT_EQ(counts.contacts(), 5);  // all but the open pair, block-block included
    EXPECT_EQ(counts.with_gouge().slipping, 2);
    EXPECT_EQ(counts.with_gouge().sticking, 2);
    ws.pair_state.pop_back();  // a state that does not match the list: no counts
    EXPECT_EQ(count_contacts(pairs, ws).contacts(), 0);
}

// On a sheared packing with both kinds of block particle, the groups are those a count over the
// particles' own kinds gives, and they split the mixed count of the series.
TEST(ContactGroups, TheGroupsOfAShearedPackingAreThoseOfTheParticlesKinds) {
    Simulation s = test::sheared_packing(8, 4);
    for (Index i = 0; i < s.p.size(); ++i)  // a block layer at the bottom, half hcp half roughness
        if (s.p.x(1, i) < 2.0) s.p.group[i].kind = i % 2 ? Kind::hcp : Kind::roughness;
    for (auto& m : s.ff.material) m = s.ff.material[0];
    s.prepare();
    s.advance(200);
    std::array<SlipStickCount, 3> by_kind{};  // gouge with gouge, hcp, roughness
    for (Index i = 0; i < s.p.size(); ++i)
        for (Index k = s.pairs.owner_begin(i); k < s.pairs.owner_end(i); ++k) {
            const PairState st = s.ws.pair_state[k];
            const Kind a = s.p.group[i].kind, b = s.p.group[s.pairs.partner[k]].kind;
            if (st == PairState::apart || (a != Kind::gouge && b != Kind::gouge)) continue;
            SlipStickCount& c = by_kind[static_cast<int>(a == Kind::gouge ? b : a)];
            (st == PairState::slipping ? c.slipping : c.sticking) += 1;
        }
    const ContactGroupCounts c = count_contacts(s.pairs, s.ws).groups();
    for (int g = 0; g < 3; ++g) {
        EXPECT_EQ(c[g].slipping, by_kind[g].slipping) << contact_group_names[g];
        EXPECT_EQ(c[g].sticking, by_kind[g].sticking) << contact_group_names[g];
        EXPECT_GT(c[g].sticking, 0) << contact_group_names[g];
    }
    const auto names = observable_names();
    const auto row = sample_observables(s.time(), s.step, s.p, s.pairs, s.ws, s.sets, s.observe);
    const auto at = [&](const std::string& name) {
        return row[std::find(names.begin(), names.end(), name) - names.begin()];
    };
    EXPECT_EQ(c[0].slipping + c[3].slipping, at("slipping"));
    EXPECT_EQ(c[0].sticking + c[3].sticking, at("sticking"));
    for (int g = 0; g < contact_group_count; ++g) {
        const double r = at("slip_stick_ratio_" + std::string(contact_group_names[g]));
        EXPECT_TRUE(r == c[g].ratio() || (std::isnan(r) && std::isnan(c[g].ratio())));
    }
}

// Known forces on the two observed sets give the stresses from each side; a layer of gouge
// centres at known heights its thickness.
TEST(Observables, TheSubstratesStressesAndTheGougeThicknessAsDefined) {
    Particles p = resting(4);  // 0..3 gouge, 4 a block particle
    for (Index i = 0; i < 4; ++i) p.x(1, i) = static_cast<double>(i);  // Y = 0, 1, 2, 3
    p.group[4].kind = Kind::hcp;
    p.x(1, 4) = 100.0;  // not gouge: outside the thickness
    // sd of 0, 1, 2, 3 = sqrt(1.25): sqrt(12 * 1.25) = sqrt(15), plus 2 x the radius 0.5
    EXPECT_NEAR(gouge_layer_thickness(p), std::sqrt(15.0) + 1.0, 1e-14);
    std::vector<BoundarySet> sets(2);
    sets[0].members = {4};  // the driver's sheet: F = (-3, 8, 0)
    sets[1].members = {0};  // the substrate's: F = (3, -8, 0)
    sets[0].x0 = sets[1].x0 = Mat3X::Zero(3, 1);
    p.f.col(4) = Vec3(-3, 8, 0);
    p.f.col(0) = Vec3(3, -8, 0);
    ObservableConfig cfg{0, 1, 2.0};
    const auto names = observable_names();
    const auto row = sample_observables(0.0, 0, p, PairList{}, ForceWorkspace{}, sets, cfg);
    const auto at = [&](const std::string& name) {
        return row[std::find(names.begin(), names.end(), name) - names.begin()];
    };
    EXPECT_EQ(at("shear_stress"), 1.5);
    EXPECT_EQ(at("normal_stress"), 4.0);
    EXPECT_EQ(at("substrate_shear_stress"), 1.5);
    EXPECT_EQ(at("substrate_normal_stress"), 4.0);
    EXPECT_EQ(at("mu"), 0.375);
    EXPECT_EQ(row.size(), names.size());
}

}  // namespace
}  // namespace gouge
