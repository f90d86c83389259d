#pragma once
// Space-filling sphere insertion after Schöpfer, Abe, Childs & Walsh (2009), Int J Rock Mech
// Min Sci 46:250: random non-overlapping insertion, then gap filling with spheres tangent to
// three neighbours (or to two neighbours and a Z wall), radii drawn uniformly from a range.
// Periodic in X, bounded by Z walls, inserted within a band of Y for the centres' extents.
// Deterministic for a seed.

#include "core/types.hpp"
#include "scene/paper_parameters.hpp"

#include <cstdint>
#include <random>
#include <vector>

namespace gouge {

struct SphereSet {
    std::vector<Vec3> x;
    std::vector<double> r;
    size_t size() const { return r.size(); }
};

struct InsertionRegion {
    double lx = paper::lx;      // periodic length in X
    double lz = paper::lz;      // Z walls at 0 and lz
    double y_lo = 0, y_hi = 1;  // every inserted sphere lies within [y_lo, y_hi] (surface)
    double rmin = paper::gouge_rmin, rmax = paper::gouge_rmax;
};

struct InsertionOptions {
    bool random_phase = true;  // phase 1: random positions (off for bonded blocks, whose
                               // particles must all touch their neighbours)
    int max_failures = 3000;   // a phase ends after this many consecutive failed tries
    std::uint64_t seed = 1;
};

// Inserts new spheres among `fixed` (already placed, not changed) and returns only the new ones.
SphereSet insert_spheres(const SphereSet& fixed, const InsertionRegion& region,
                         const InsertionOptions& options);

}  // namespace gouge
