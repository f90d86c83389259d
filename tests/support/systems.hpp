#pragma once
// Small systems built directly in C++ for the analytic and conservation tests.

#include "engine/simulation.hpp"
#include "scene/lattice_gas.hpp"
#include "scene/paper_parameters.hpp"

#include <cstring>
#include <initializer_list>

namespace gouge::test {

struct Sphere {
    Id id;
    Vec3 x;
    double r;
    Vec3 v = Vec3::Zero();
    Vec3 w = Vec3::Zero();
    Group g = Group{Kind::gouge, Block::none};
};

inline Particles spheres(std::initializer_list<Sphere> list) {
    Particles p;
    p.resize(static_cast<Index>(list.size()));
    Index i = 0;
    for (const Sphere& s : list) {
        p.id[i] = s.id;
        p.x.col(i) = s.x;
        p.radius[i] = s.r;
        p.v.col(i) = s.v;
        p.w.col(i) = s.w;
        p.group[i] = s.g;
        ++i;
    }
    set_mass_from_density(p, 1.0);
    return p;
}

// The paper's materials for every pair of kinds.
inline void paper_materials(ForceField& ff) {
    const HookeCundallStrack gouge{paper::k_contact, paper::k_contact, paper::mu_gouge,
                                   paper::mu_gouge};
    const HookeCundallStrack block{paper::k_contact, paper::k_contact, paper::mu_block,
                                   paper::mu_block};
    const HookeCundallStrack repulsion{paper::k_bond, 0.0, 0.0, 0.0};
    ff.set_material(Kind::gouge, Kind::gouge, gouge, "hooke_cundall_strack");
    ff.set_material(Kind::gouge, Kind::hcp, block, "hooke_cundall_strack");
    ff.set_material(Kind::gouge, Kind::roughness, block, "hooke_cundall_strack");
    ff.set_material(Kind::hcp, Kind::hcp, repulsion, "elastic_repulsion");
    ff.set_material(Kind::hcp, Kind::roughness, repulsion, "elastic_repulsion");
    ff.set_material(Kind::roughness, Kind::roughness, repulsion, "elastic_repulsion");
}

inline void z_walls(ForceField& ff, double lz = paper::lz, double k = paper::k_contact) {
    ff.walls.push_back(ElasticWall{2, 0.0, 1.0, k});
    ff.walls.push_back(ElasticWall{2, lz, -1.0, k});
}

inline void y_walls(ForceField& ff, double lo, double hi, double k = paper::k_contact) {
    ff.walls.push_back(ElasticWall{1, lo, 1.0, k});
    ff.walls.push_back(ElasticWall{1, hi, -1.0, k});
}

inline Simulation make_sim(Particles p, double dt, bool periodic = false, double lx = 0.0) {
    Simulation s;
    s.p = std::move(p);
    s.box.periodic_x = periodic;
    s.box.lx = lx;
    s.dt = dt;
    s.skin = 0.1;
    paper_materials(s.ff);
    return s;
}

// A dense soft packing (radii U[0.35, 0.55] on a unit lattice, about a third of neighbours
// overlapping, k = 1e5), periodic in X, between Z walls; its top row is driven in X and its
// bottom row held: a sheared frictional packing with lively contact history.
Simulation sheared_packing(int nx = 16, int ny = 6, std::uint64_t seed = 7);

inline bool bitwise_equal(const Mat3X& a, const Mat3X& b) {
    if (a.cols() != b.cols()) return false;
    return std::memcmp(a.data(), b.data(), sizeof(double) * 3 * a.cols()) == 0;
}

// Four layers of spheres with radii U[0.35, 0.55] on a unit lattice (about a third of the
// neighbour pairs overlap) between Z walls, periodic in X, with the paper's frictions and a soft
// stiffness k, so that the initial overlaps drive a lively, persistent contact network.
inline Simulation soft_lattice(int nx, int ny, std::uint64_t seed, double speed, double spin,
                               double origin_z, double k = 1e5) {
    LatticeGasSpec spec;
    spec.nx = nx;
    spec.ny = ny;
    spec.nz = 4;
    spec.spacing = 1.0;
    spec.origin_z = origin_z;
    spec.speed = speed;
    spec.spin = spin;
    spec.seed = seed;
    Simulation s = make_sim(lattice_gas(spec), 1e-4, true, nx * spec.spacing);
    for (auto& m : s.ff.material) m.kn *= k / paper::k_contact, m.ks *= k / paper::k_contact;
    z_walls(s.ff, origin_z + 3 + origin_z, k);
    return s;
}

inline Simulation sheared_packing(int nx, int ny, std::uint64_t seed) {
    Simulation s = soft_lattice(nx, ny, seed, 0.3, 0.5, 0.56);
    BoundarySet top, bottom;
    top.name = "top";
    bottom.name = "bottom";
    for (Index i = 0; i < s.p.size(); ++i) {
        if (s.p.x(1, i) > ny - 1) top.members.push_back(i);
        if (s.p.x(1, i) < 1) bottom.members.push_back(i);
    }
    top.axis[0].ramp = VelocityRamp{0.5, 0.0, 0.01};
    attach(top, s.p);
    attach(bottom, s.p);
    s.sets = {top, bottom};
    s.observe.stress_set = 0;
    s.observe.bottom_set = 1;
    s.observe.area = nx * 4.0;
    s.sample_every = 10;
    return s;
}

}  // namespace gouge::test
