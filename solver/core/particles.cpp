#include "core/particles.hpp"

#include <numbers>

namespace gouge {

namespace {

void set_mass(Particles& p, double factor) {
    for (Index i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        p.mass[i] = factor * r * r * r;
        p.inv_mass[i] = 1.0 / p.mass[i];
        p.inv_inertia[i] = p.rotates(i) ? 1.0 / p.inertia(i) : 0.0;
    }
}

}  // namespace

void set_mass_from_density(Particles& p, double density) {
    set_mass(p, density * 4.0 / 3.0 * std::numbers::pi);
}

void set_mass_r_cubed(Particles& p, double density) {
    set_mass(p, density);
}

}  // namespace gouge
