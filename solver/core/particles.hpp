#pragma once
// Particle store: structure of arrays, double precision. Column i of every array is particle i
// (its array position); `id` is the stable identity that files and contact history refer to.

#include "core/groups.hpp"
#include "core/types.hpp"

#include <vector>

namespace gouge {

struct Particles {
    Mat3X x;       // position (unwrapped in X: periodic images are handled by the pair list)
    Mat3X v;       // velocity
    Mat3X w;       // angular velocity
    Mat3X f;       // force of the last evaluation
    Mat3X torque;  // torque of the last evaluation
    VecX radius;
    VecX mass;
    VecX inv_mass;     // 0 for a particle whose motion is prescribed
    VecX inv_inertia;  // 0 for a particle that does not rotate (blocks) or is prescribed
    std::vector<Id> id;
    std::vector<Group> group;

    Index size() const { return static_cast<Index>(id.size()); }

    void resize(Index n) {
        x.setZero(3, n);
        v.setZero(3, n);
        w.setZero(3, n);
        f.setZero(3, n);
        torque.setZero(3, n);
        radius.setZero(n);
        mass.setZero(n);
        inv_mass.setZero(n);
        inv_inertia.setZero(n);
        id.assign(n, 0);
        group.assign(n, Group{});
    }

    double inertia(Index i) const { return 0.4 * mass[i] * radius[i] * radius[i]; }
    bool rotates(Index i) const { return group[i].kind == Kind::gouge; }
};

// Mass and inertia from radius and density, m = rho (4/3) pi r^3, I = (2/5) m r^2.
// Block particles do not rotate: their inverse inertia is zero.
void set_mass_from_density(Particles& p, double density);

// ESyS-Particle's default for spheres created without a mass: m = rho r^3 (no 4/3 pi),
// I = (2/5) m r^2 (docs/reference/scene.md, "mass").
void set_mass_r_cubed(Particles& p, double density);

}  // namespace gouge
