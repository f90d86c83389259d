#pragma once
// The layer split along X into one slab per rank, for a run spread over MPI ranks.
//
// Rank s owns the particles whose X lies in [lo + s w, lo + (s + 1) w), w = length / ranks; on a
// periodic box X is first wrapped into [0, lx), and the last slab meets the first across the seam.
// Ownership is decided only when the pair list is rebuilt (a particle moves less than half the
// skin in between), so a slab's owned particles are fixed between two builds.
//
// A rank also holds ghosts: the particles of its neighbours within the halo of its faces, read
// but never integrated there. The halo is the reach of every force the rank evaluates for its
// own particles: the pair list's cutoff 2 r_max + skin, which also covers every bond (a bond joins
// two touching particles). A slab is at least one halo wide, so a particle is a ghost only on the
// two ranks beside its owner (on one rank, when there are two ranks, or none when there is one).

#include "core/box.hpp"

#include <array>
#include <string>

namespace gouge::domain {

struct Slabs {
    int ranks = 1;
    bool periodic = true;
    double lo = 0.0;      // X where slab 0 begins (0 on a periodic box)
    double length = 0.0;  // X extent split (lx on a periodic box)
    double width = 0.0;   // length / ranks
    double halo = 0.0;

    // X of a position in the split extent: wrapped into [lo, lo + length) on a periodic box.
    double folded(double x) const;
    // The rank that owns a particle at X (clamped to the end slabs on a box that is not periodic).
    int owner(double x) const;
    // The ranks other than its owner on which a particle at X is a ghost: -1 for none. [0] is the
    // rank before the owner, [1] the rank after; equal when there are two ranks and X is within
    // the halo of both faces, and then listed once ([1] = -1).
    std::array<int, 2> ghost_ranks(double x) const;
    int before(int rank) const;  // the rank across a slab's lower face, -1 for none
    int after(int rank) const;   // the rank across its upper face, -1 for none
};

// Splits the box over `ranks` slabs with ghosts within `halo`. On a box that is not periodic in X
// the extent [x_min, x_max] of the particles is split. Throws ConfigError, naming the numbers,
// when the split cannot work: fewer than one rank, or slabs narrower than the halo.
Slabs make_slabs(const Box& box, double x_min, double x_max, int ranks, double halo);

// "2 ranks: slabs of 35 L0 along X, halo 1.2 L0" for a log line.
std::string describe(const Slabs& s);

}  // namespace gouge::domain
