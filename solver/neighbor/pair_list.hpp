#pragma once
// Half Verlet list in CSR form, built on a cell grid, periodic in X.
//
// Pair k = (owner i, partner j) with i < j, listed under i in ascending j. The list holds every
// pair closer than ri + rj + skin at build time; it stays valid until some particle has moved
// more than skin/2 from its position at the build. The periodic image is fixed at build time as
// a shift added to x_j - x_i, so positions need never be wrapped.
//
// The contact history lives beside the pairs (one ShearHistory per pair) and is carried over to
// the new list at each rebuild by matching partners. A reverse index (pairs by partner) lets the
// force gather visit every particle's pairs in a fixed order, so sums are identical at any
// thread count.

#include "contact/hooke_cundall_strack.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"

#include <cstdint>
#include <vector>

namespace gouge {

struct PairList {
    std::vector<Index> start;            // size n + 1: pairs of owner i are [start[i], start[i+1])
    std::vector<Index> partner;          // j of each pair
    std::vector<Index> owner;            // i of each pair (the inverse of start)
    std::vector<double> shift_x;         // periodic shift added to x_j - x_i
    std::vector<std::uint8_t> material;  // row of the material table
    std::vector<ShearHistory> history;
    std::vector<Index> reverse_start;  // size n + 1: pairs where particle j is the partner
    std::vector<Index> reverse_pair;

    Mat3X x_at_build;  // positions at the last build: rebuild test and exact restart
    double skin = 0.0;
    std::int64_t builds = 0;

    Index pair_count() const { return static_cast<Index>(partner.size()); }
    Index owner_begin(Index i) const { return start[i]; }
    Index owner_end(Index i) const { return start[i + 1]; }
};

// Which pairs the list leaves out: bonded pairs (the bond carries their force) and pairs within
// one rigid body (a boundary set without internal forces).
struct PairExclusions {
    std::vector<Index> start;        // CSR by particle
    std::vector<Index> partner;      // ascending within each particle
    std::vector<std::int32_t> body;  // per particle, 0 or its rigid body (empty: none)
    // Per particle, 1 for a ghost of a run spread over ranks (empty: none): the pairs of two
    // ghosts are left out (solver/domain/subdomain.hpp).
    std::vector<std::uint8_t> ghost;
    bool excluded(Index i, Index j) const;
};

// Builds the list from the positions `x` (normally p.x; on restart the stored x_at_build), keeping
// the history of pairs present in `old` (pass an empty list when there is none). A pair's
// material row is material_row(kind_i, kind_j).
void build_pair_list(const Particles& p, const Mat3X& x, const Box& box, double skin,
                     const PairExclusions& exclusions, const PairList& old, PairList& out);

inline std::uint8_t material_row(Kind a, Kind b) {
    return static_cast<std::uint8_t>(static_cast<int>(a) * kind_count + static_cast<int>(b));
}

}  // namespace gouge
