// The split of a layer into slabs along X (solver/domain/slabs.hpp): who owns a particle, where
// it is a ghost, and the splits that are refused.
#include "core/errors.hpp"
#include "domain/slabs.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gouge;
using domain::make_slabs;

namespace {

Box periodic(double lx) {
    Box b;
    b.periodic_x = true;
    b.lx = lx;
    return b;
}

}  // namespace

TEST(Slabs, OwnersFollowTheWrappedPosition) {
    const auto s = make_slabs(periodic(20.0), 0, 0, 4, 1.5);
    EXPECT_DOUBLE_EQ(s.width, 5.0);
    EXPECT_EQ(s.owner(0.0), 0);
    EXPECT_EQ(s.owner(4.999), 0);
    EXPECT_EQ(s.owner(5.0), 1);
    EXPECT_EQ(s.owner(19.999), 3);
    // Positions are never wrapped in the state: an image's owner is the original's.
    EXPECT_EQ(s.owner(20.0 + 7.0), 1);
    EXPECT_EQ(s.owner(-1.0), 3);
    EXPECT_EQ(s.owner(-20.0 + 12.0), 2);
    // A tiny negative X folds to (just below) lx, never to a slab past the last.
    EXPECT_EQ(s.owner(-1e-300), 3);
}

TEST(Slabs, GhostsLieWithinTheHaloOfANeighboursFace) {
    const auto s = make_slabs(periodic(20.0), 0, 0, 4, 1.5);
    EXPECT_EQ(s.ghost_ranks(7.5), (std::array<int, 2>{-1, -1}));  // mid-slab: no ghost
    EXPECT_EQ(s.ghost_ranks(5.5), (std::array<int, 2>{0, -1}));   // near slab 1's lower face
    EXPECT_EQ(s.ghost_ranks(9.0), (std::array<int, 2>{-1, 2}));   // near its upper face
    // Across the periodic seam: slab 0's lower face meets slab 3, and the other way round.
    EXPECT_EQ(s.ghost_ranks(0.2), (std::array<int, 2>{3, -1}));
    EXPECT_EQ(s.ghost_ranks(19.9), (std::array<int, 2>{-1, 0}));
    EXPECT_EQ(s.ghost_ranks(19.9 - 40.0), (std::array<int, 2>{-1, 0}));
}

TEST(Slabs, TwoRanksListTheOtherRankOnce) {
    const auto s = make_slabs(periodic(4.0), 0, 0, 2, 1.5);
    // Within the halo of both faces of slab 0 ([0, 2)): a ghost on rank 1, once.
    EXPECT_EQ(s.ghost_ranks(1.0), (std::array<int, 2>{1, -1}));
    EXPECT_EQ(s.ghost_ranks(3.9), (std::array<int, 2>{-1, 0}));
}

TEST(Slabs, OneRankHasNoGhosts) {
    const auto s = make_slabs(periodic(20.0), 0, 0, 1, 1.5);
    EXPECT_EQ(s.owner(13.0), 0);
    EXPECT_EQ(s.ghost_ranks(0.1), (std::array<int, 2>{-1, -1}));
    EXPECT_EQ(s.before(0), -1);
    EXPECT_EQ(s.after(0), -1);
}

TEST(Slabs, ABoxNotPeriodicSplitsTheParticlesExtent) {
    Box b;
    b.periodic_x = false;
    const auto s = make_slabs(b, -3.0, 9.0, 3, 1.0);
    EXPECT_DOUBLE_EQ(s.lo, -3.0);
    EXPECT_DOUBLE_EQ(s.width, 4.0);
    EXPECT_EQ(s.owner(-3.0), 0);
    EXPECT_EQ(s.owner(-10.0), 0);  // beyond the ends: the end slabs
    EXPECT_EQ(s.owner(12.0), 2);
    EXPECT_EQ(s.before(0), -1);
    EXPECT_EQ(s.after(2), -1);
    EXPECT_EQ(s.ghost_ranks(-2.9), (std::array<int, 2>{-1, -1}));  // no rank before slab 0
    EXPECT_EQ(s.ghost_ranks(0.5), (std::array<int, 2>{-1, 1}));
    EXPECT_EQ(s.ghost_ranks(12.0), (std::array<int, 2>{-1, -1}));  // beyond the last face
}

TEST(Slabs, ASplitThatCannotWorkIsRefusedNamingTheNumbers) {
    try {
        make_slabs(periodic(20.0), 0, 0, 16, 1.5);
        FAIL() << "16 slabs of 1.25 L0 under a halo of 1.5 L0 were accepted";
    } catch (const ConfigError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("16 ranks"), std::string::npos) << m;
        EXPECT_NE(m.find("1.5 L0"), std::string::npos) << m;
        EXPECT_NE(m.find("1.25 L0"), std::string::npos) << m;
        EXPECT_NE(m.find("at most 13 ranks"), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;  // one line
    }
    EXPECT_NO_THROW(make_slabs(periodic(20.0), 0, 0, 13, 1.5));
    EXPECT_THROW(make_slabs(periodic(20.0), 0, 0, 0, 1.5), ConfigError);
    EXPECT_THROW(make_slabs(periodic(20.0), 0, 0, 2, 0.0), ConfigError);
    EXPECT_THROW(make_slabs(periodic(20.0), 0, 0, 2, NAN), ConfigError);
    Box b;
    b.periodic_x = false;
    EXPECT_THROW(make_slabs(b, 1.0, 1.0, 2, 0.5), ConfigError);  // no extent to split
}
