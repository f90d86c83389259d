#pragma once
// A tether: a particle on a linear 3D spring to an anchor point that a boundary set moves, as
// ESyS-Particle ties a driving plate to its outer particles (NRotBondedWallPrms, its
// BondedWallInteraction: F = k D, D the particle's displacement relative to the wall's). The
// spring pulls the particle towards its anchor; the anchor (the plate) feels the opposite.

#include "core/types.hpp"

namespace gouge {

struct Tether {
    Index particle = 0;  // array position
    double k = 0.0;      // spring stiffness (force per length)
    Vec3 anchor = Vec3::Zero();
};

// One component of the force on the particle at coordinate x with its anchor at `anchor`.
inline double tether_force(double k, double anchor, double x) {
    return k * (anchor - x);
}

}  // namespace gouge
