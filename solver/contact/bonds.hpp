#pragma once
// Bonds between block particles, stored apart from the pair list (they never break, so they
// never need searching). Each bond keeps the periodic shift it had at creation.

#include "contact/bonded_spring.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/pair_list.hpp"

#include <vector>

namespace gouge {

struct Bonds {
    BondedSpring law;
    std::vector<Index> i, j;      // i < j
    std::vector<double> r0;       // equilibrium length
    std::vector<double> shift_x;  // periodic shift added to x_j - x_i
    // Per particle: the bonds it takes part in (ascending), for the gather.
    std::vector<Index> by_particle_start;
    std::vector<Index> by_particle;

    Index size() const { return static_cast<Index>(i.size()); }
    void add(Index a, Index b, double length, double shift);
    // Rebuilds by_particle_* after bonds were added.
    void index(Index particle_count);
    // Removes the bonds whose two ends lie in one rigid body (`body` as rigid_bodies() gives it;
    // empty: none) and re-indexes.
    void drop_within(const std::vector<std::int32_t>& body, Index particle_count);
    // Bonded pairs, which the pair list must leave out.
    PairExclusions exclusions(Index particle_count) const;
};

// Bonds every pair of particles of the same block (both non-gouge) whose gap is below
// tolerance * (ri + rj). Equilibrium length ri + rj (the paper's).
Bonds make_bonds(const Particles& p, const Box& box, double tolerance, double kr);

}  // namespace gouge
