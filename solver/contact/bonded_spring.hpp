#pragma once
// Unbreakable radial bond between two block particles (Place & Mora 1999; Wang et al. 2006):
//   F = kr * (d - r0) along the centre line, in tension and in compression.
// r0 is the equilibrium length, ri + rj by the paper's definition (docs/reference/units.md). No
// moment: block particles do not rotate.

#include "core/types.hpp"

namespace gouge {

struct BondedSpring {
    double kr = 0.0;
};

// Force on particle i; d_vec = x_j - x_i (periodic image applied), d = |d_vec| > 0.
inline Vec3 evaluate(const BondedSpring& law, const Vec3& d_vec, double d, double r0,
                     double k_scale) {
    return (law.kr * k_scale * (d - r0) / d) * d_vec;
}

}  // namespace gouge
