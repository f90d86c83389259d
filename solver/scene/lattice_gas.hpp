#pragma once
// A dense granular gas for tests and benchmarks: polydisperse spheres on a simple cubic lattice
// with random radii and random velocities, so that contacts form and break all the time. No
// overlaps at the start (the spacing exceeds the largest diameter). Deterministic for a seed.

#include "core/particles.hpp"
#include "scene/paper_parameters.hpp"

#include <cstdint>

namespace gouge {

struct LatticeGasSpec {
    int nx = 10, ny = 10, nz = 5;
    double spacing = 1.12;
    double rmin = paper::gouge_rmin, rmax = paper::gouge_rmax;  // the gouge's radii
    double speed = 0.5;      // each velocity component uniform in [-speed, speed]
    double spin = 0.0;       // each angular velocity component uniform in [-spin, spin]
    double origin_z = 0.56;  // centre of the first layer in Z
    std::uint64_t seed = 1;
};

// Gouge particles, ids 1..N, density 1.
Particles lattice_gas(const LatticeGasSpec& spec);

}  // namespace gouge
