#pragma once
// Small systems built directly in C++ for the analytic and conservation tests.

#include "engine/simulation.hpp"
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

inline bool bitwise_equal(const Mat3X& a, const Mat3X& b) {
    if (a.cols() != b.cols()) return false;
    return std::memcmp(a.data(), b.data(), sizeof(double) * 3 * a.cols()) == 0;
}

}  // namespace gouge::test
