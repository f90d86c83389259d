// A run split over ranks (solver/domain/subdomain.hpp, ghost_exchange.hpp): every owned particle
// gets the force of the one-rank run to the bit, and ghosts kept up to date by the exchange keep
// it so step after step, at any rank count.
#include "core/errors.hpp"
#include "domain/ghost_exchange.hpp"
#include "domain/ordered_gather.hpp"
#include "domain/slab_partition.hpp"
#include "domain/subdomain.hpp"
#include "io/scene_loader.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>

using namespace gouge;

namespace {

int rank_of() {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}
int ranks() {
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

// The sheared frictional packing of the tests (periodic in X, 16 L0 long: three slabs fit its
// halo of 1.2 L0), sheared for a while so that its contacts carry history.
Simulation sheared(std::int64_t steps) {
    Simulation s = test::sheared_packing(16, 6, 7);
    s.prepare();
    s.advance(steps);
    return s;
}

domain::Slabs slabs_of(const Simulation& s) {
    return domain::make_slabs(s.box, 0, 0, ranks(), domain::halo_of(s));
}

}  // namespace

TEST(Split, EveryParticleIsOwnedOnceAndGhostsAreFewerThanOwned) {
    const Simulation whole = sheared(0);
    domain::Subdomain sub;
    const Simulation local = domain::split(whole, slabs_of(whole), rank_of(), sub);
    std::int64_t owned = 0, ghosts = 0;
    for (Index l = 0; l < sub.local_count(); ++l) (sub.owns(l) ? owned : ghosts) += 1;
    EXPECT_EQ(domain::sum_counts(MPI_COMM_WORLD, owned), whole.p.size());
    EXPECT_EQ(local.p.size(), sub.local_count());
    if (ranks() == 1) {
        EXPECT_EQ(ghosts, 0);
    } else {
        EXPECT_GT(ghosts, 0);
    }
    EXPECT_LT(ghosts, owned);
    for (Index l = 1; l < sub.local_count(); ++l)
        EXPECT_LT(sub.global[static_cast<size_t>(l) - 1], sub.global[static_cast<size_t>(l)]);
}

TEST(Split, OwnedForcesHaveTheOneRankBits) {
    const Simulation whole = sheared(300);
    Simulation ref = whole;
    compute_forces(ref.p, ref.ff, ref.bonds, ref.pairs, ref.dt, ref.ws);
    domain::Subdomain sub;
    Simulation local = domain::split(whole, slabs_of(whole), rank_of(), sub);
    compute_forces(local.p, local.ff, local.bonds, local.pairs, local.dt, local.ws);
    EXPECT_TRUE(test::bitwise_equal(domain::gather_owned(MPI_COMM_WORLD, sub, local.p.f), ref.p.f));
    EXPECT_TRUE(test::bitwise_equal(domain::gather_owned(MPI_COMM_WORLD, sub, local.p.torque),
                                    ref.p.torque));
}

TEST(Split, GhostsExchangedEveryStepKeepTheOneRankBits) {
    // A wider skin (a speed setting: the same bits) so that a window of steps holds no rebuild.
    Simulation whole = sheared(300);
    whole.set_skin(0.4);
    domain::Subdomain sub;
    Simulation local = domain::split(whole, slabs_of(whole), rank_of(), sub);
    const std::int64_t builds = whole.pairs.builds, local_builds = local.pairs.builds;
    const int steps = 40;
    whole.advance(steps);
    for (int s = 0; s < steps; ++s) {
        local.advance(1);
        domain::exchange_ghosts(MPI_COMM_WORLD, sub, local.p);
    }
    // No particle moved half the skin: the lists (and the split) still hold.
    ASSERT_EQ(whole.pairs.builds, builds) << "the window holds a rebuild: shorten it";
    ASSERT_EQ(local.pairs.builds, local_builds);
    EXPECT_TRUE(
        test::bitwise_equal(domain::gather_owned(MPI_COMM_WORLD, sub, local.p.x), whole.p.x));
    EXPECT_TRUE(
        test::bitwise_equal(domain::gather_owned(MPI_COMM_WORLD, sub, local.p.v), whole.p.v));
    EXPECT_TRUE(
        test::bitwise_equal(domain::gather_owned(MPI_COMM_WORLD, sub, local.p.w), whole.p.w));
}

TEST(Split, WithoutTheExchangeGhostsGoStale) {
    // The test above can fail: without the exchange the owned particles at the faces drift away
    // from the one-rank run.
    if (ranks() == 1) GTEST_SKIP() << "one rank has no ghosts";
    Simulation whole = sheared(300);
    domain::Subdomain sub;
    Simulation local = domain::split(whole, slabs_of(whole), rank_of(), sub);
    whole.advance(50);
    local.advance(50);
    EXPECT_FALSE(
        test::bitwise_equal(domain::gather_owned(MPI_COMM_WORLD, sub, local.p.v), whole.p.v));
}

namespace {

// The whole run's state and series against a rank's part of it spread over every rank.
void expect_same_run(Simulation& whole, Simulation& local) {
    auto& part = dynamic_cast<domain::SlabPartition&>(*local.partition);
    Particles p;
    std::vector<BoundarySet> sets;
    part.gather_state(local, p, sets);
    EXPECT_TRUE(test::bitwise_equal(p.x, whole.p.x));
    EXPECT_TRUE(test::bitwise_equal(p.v, whole.p.v));
    EXPECT_TRUE(test::bitwise_equal(p.w, whole.p.w));
    EXPECT_TRUE(test::bitwise_equal(p.f, whole.p.f));
    EXPECT_TRUE(test::bitwise_equal(p.torque, whole.p.torque));
    ASSERT_EQ(local.series.columns.size(), whole.series.columns.size());
    for (size_t c = 0; c < whole.series.columns.size(); ++c) {
        const auto& a = local.series.columns[c];
        const auto& b = whole.series.columns[c];
        ASSERT_EQ(a.size(), b.size()) << whole.series.names[c];
        EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
            << whole.series.names[c];
    }
    for (size_t s = 0; s < sets.size(); ++s)
        EXPECT_TRUE(sets[s].offset(whole.time()) == whole.sets[s].offset(whole.time()));
}

}  // namespace

TEST(Spread, AShearedPackingRunsWithRebuildsToTheOneRankBits) {
    Simulation whole = sheared(100);
    Simulation local = domain::spread(MPI_COMM_WORLD, whole);
    const std::int64_t builds = whole.pairs.builds;
    whole.advance(3000);
    local.advance(3000);
    EXPECT_GT(whole.pairs.builds, builds + 10) << "the test needs rebuilds";
    const auto& part = dynamic_cast<const domain::SlabPartition&>(*local.partition);
    if (ranks() > 1) {
        EXPECT_GT(domain::sum_counts(MPI_COMM_WORLD, part.migrations()), 10)
            << "the test needs particles that cross a face";
    }
    expect_same_run(whole, local);
}

namespace {

// The smoke scene (bonded blocks, the gouge between them, both outer sheets held by servos,
// damping), with the paper's friction so that contacts slip and stick; `change` edits its JSON.
Simulation smoke_scene(const std::function<void(nlohmann::json&)>& change = nullptr) {
    std::ifstream in(std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json");
    nlohmann::json doc = nlohmann::json::parse(in);
    for (auto& m : doc["materials"])
        if (m["law"] == "hooke_cundall_strack") m["mu_static"] = m["mu_dynamic"] = 0.5;
    if (change) change(doc);
    LoadedScene s =
        load_scene(doc, "smoke.json", std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes");
    s.sim.prepare();
    // Pressed together for a while, so that the sets carry forces that every rank adds to.
    s.sim.advance(30000);
    return std::move(s.sim);
}

void expect_spread_run_equal(Simulation& whole, std::int64_t steps) {
    Simulation local = domain::spread(MPI_COMM_WORLD, whole);
    whole.advance(steps);
    local.advance(steps);
    expect_same_run(whole, local);
}

}  // namespace

TEST(Spread, BondedBlocksHeldByServosRunToTheOneRankBits) {
    Simulation whole = smoke_scene();
    expect_spread_run_equal(whole, 1500);
}

TEST(Spread, ATetheredPlateAndARigidBlockRunToTheOneRankBits) {
    Simulation whole = smoke_scene([](nlohmann::json& doc) {
        auto& sets = doc["boundary_sets"];
        sets[1]["tether"] = 1e6;
        sets[1]["y"]["servo"] = {{"stress", 6000.0}, {"push", "-"}};
        sets[0]["select"] = {{"groups", {"substrate_hcp", "substrate_roughness"}}};
        sets[0]["internal_forces"] = false;
    });
    expect_spread_run_equal(whole, 1500);
}

TEST(Spread, AServoHeldAcrossRanksRunsToTheOneRankBits) {
    // The sheared packing's top row also held in Y by a servo far from its cap: its speed, and
    // so every position after it, follows the bits of the set's force summed over the ranks.
    Simulation whole = sheared(100);
    Servo servo;
    servo.load = 2000.0;
    servo.push = -1.0;
    servo.gain = 1e-4;
    servo.max_speed = 1e3;
    whole.sets[0].axis[1].servo = servo;
    expect_spread_run_equal(whole, 1500);
    EXPECT_GT(std::abs(whole.sets[0].axis[1].servo->speed), 0.0);
}

TEST(Spread, VelocityVerletIsRefusedOverRanks) {
    Simulation whole = sheared(0);
    whole.integrator = Integrator::velocity_verlet;
    EXPECT_THROW(domain::spread(MPI_COMM_WORLD, whole), ConfigError);
}

TEST(Spread, MoreRanksThanSlabsIsRefusedBeforeAnyWork) {
    // The sheared packing is 16 L0 long with a halo of 1.2 L0: 13 ranks fit, 14 do not. Split
    // over a communicator of this rank alone, 14 slabs are asked of make_slabs directly.
    const Simulation whole = sheared(0);
    EXPECT_NO_THROW(domain::make_slabs(whole.box, 0, 0, 13, domain::halo_of(whole)));
    EXPECT_THROW(domain::make_slabs(whole.box, 0, 0, 14, domain::halo_of(whole)), ConfigError);
}
