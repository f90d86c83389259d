#include "scene/lattice_gas.hpp"

#include <random>

namespace gouge {

Particles lattice_gas(const LatticeGasSpec& s) {
    Particles p;
    p.resize(s.nx * s.ny * s.nz);
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto sym = [&](double a) { return a * (2.0 * unit(rng) - 1.0); };
    Index i = 0;
    for (int z = 0; z < s.nz; ++z)
        for (int y = 0; y < s.ny; ++y)
            for (int x = 0; x < s.nx; ++x, ++i) {
                p.id[i] = i + 1;
                p.group[i] = Group{Kind::gouge, Block::none};
                p.x.col(i) =
                    Vec3((x + 0.5) * s.spacing, (y + 0.5) * s.spacing, s.origin_z + z * s.spacing);
                p.radius[i] = s.rmin + (s.rmax - s.rmin) * unit(rng);
                p.v.col(i) = Vec3(sym(s.speed), sym(s.speed), sym(s.speed));
                p.w.col(i) = Vec3(sym(s.spin), sym(s.spin), sym(s.spin));
            }
    set_mass_from_density(p, 1.0);
    return p;
}

}  // namespace gouge
