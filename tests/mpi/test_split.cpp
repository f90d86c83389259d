// A run split over ranks (solver/domain/subdomain.hpp, ghost_exchange.hpp): every owned particle
// gets the force of the one-rank run to the bit, and ghosts kept up to date by the exchange keep
// it so step after step, at any rank count.
#include "domain/ghost_exchange.hpp"
#include "domain/ordered_gather.hpp"
#include "domain/subdomain.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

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
