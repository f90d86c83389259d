#pragma once
// Frictionless elastic plane (the Z walls of the paper): F = k * (r - distance) along the wall's
// normal while the sphere overlaps it, zero otherwise.

#include <cstdint>

namespace gouge {

struct ElasticWall {
    std::uint8_t axis = 2;  // 0 x, 1 y, 2 z
    double position = 0.0;  // plane coordinate on that axis
    double side = 1.0;      // +1: particles live above the plane; -1: below
    double k = 0.0;
};

// Force component along `axis` on a sphere at coordinate c with radius r.
inline double evaluate(const ElasticWall& wall, double c, double r, double k_scale) {
    const double gap = wall.side * (c - wall.position);
    const double overlap = r - gap;
    return overlap > 0.0 ? wall.side * wall.k * k_scale * overlap : 0.0;
}

}  // namespace gouge
