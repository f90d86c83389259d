#include "contact/force_field.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gouge {

void ForceField::set_material(Kind a, Kind b, const HookeCundallStrack& law,
                              const std::string& name) {
    material[material_row(a, b)] = law;
    material[material_row(b, a)] = law;
    law_name[material_row(a, b)] = name;
    law_name[material_row(b, a)] = name;
}

double ForceField::max_stiffness(Kind k, double radius, double rmax, const Bonds& bonds) const {
    double kmax = 0.0;
    const double pair_scale = scaling == StiffnessScaling::radius ? (radius + rmax) / 4.0 : 1.0;
    for (int other = 0; other < kind_count; ++other) {
        const auto& law = material[material_row(k, static_cast<Kind>(other))];
        kmax = std::max({kmax, law.kn * pair_scale, law.ks * pair_scale});
    }
    if (k != Kind::gouge) kmax = std::max(kmax, bonds.law.kr * pair_scale);
    const double wall_scale = scaling == StiffnessScaling::radius ? std::numbers::pi * radius : 1.0;
    for (const auto& w : walls) kmax = std::max(kmax, w.k * wall_scale);
    return kmax;
}

namespace {

template <class Law>
void pair_forces(const Particles& p, const std::array<Law, kind_count * kind_count>& material,
                 bool radius_scaling, PairList& pairs, double dt, ForceWorkspace& ws) {
    const Index n = p.size();
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Vec3 xi = p.x.col(i);
        const Vec3 vi = p.v.col(i);
        const Vec3 wi = p.w.col(i);
        const double ri = p.radius[i];
        for (Index k = pairs.owner_begin(i); k < pairs.owner_end(i); ++k) {
            const Index j = pairs.partner[k];
            Vec3 d = p.x.col(j) - xi;
            d[0] += pairs.shift_x[k];
            const double rj = p.radius[j];
            const double sum = ri + rj;
            const double dist2 = d.squaredNorm();
            if (dist2 >= sum * sum) {
                pairs.history[k] = ShearHistory{};
                ws.pair_force.col(k).setZero();
                ws.pair_torque_i.col(k).setZero();
                ws.pair_torque_j.col(k).setZero();
                ws.pair_state[k] = PairState::apart;
                continue;
            }
            const double dist = std::sqrt(dist2);
            const Vec3 nrm = d / dist;
            const double li = dist * ri / sum;  // contact point splits the centre line
            const double lj = dist * rj / sum;  // in the ratio of the radii
            const Vec3 vci = vi + wi.cross(li * nrm);
            const Vec3 vcj = p.v.col(j) + Vec3(p.w.col(j)).cross(-lj * nrm);
            const Vec3 vrel = vci - vcj;
            const Vec3 vt = vrel - nrm * nrm.dot(vrel);
            const double scale = radius_scaling ? sum / 4.0 : 1.0;
            const ContactForce cf = evaluate(material[pairs.material[k]], nrm, sum - dist, vt, dt,
                                             scale, pairs.history[k]);
            ws.pair_force.col(k) = cf.normal + cf.tangential;
            const Vec3 arm_i = li * nrm;
            ws.pair_torque_i.col(k) = arm_i.cross(cf.tangential);
            ws.pair_torque_j.col(k) = (lj * nrm).cross(cf.tangential);
            ws.pair_state[k] = pairs.history[k].sliding ? PairState::slipping : PairState::sticking;
        }
    }
}

}  // namespace

void compute_forces(Particles& p, const ForceField& ff, const Bonds& bonds, PairList& pairs,
                    double dt, ForceWorkspace& ws) {
    const Index n = p.size();
    const Index np = pairs.pair_count();
    const Index nb = bonds.size();
    if (ws.pair_force.cols() != np) {
        ws.pair_force.resize(3, np);
        ws.pair_torque_i.resize(3, np);
        ws.pair_torque_j.resize(3, np);
        ws.pair_state.resize(np);
    }
    if (ws.bond_force.cols() != nb) ws.bond_force.resize(3, nb);
    const bool radius_scaling = ff.scaling == StiffnessScaling::radius;

#pragma omp parallel
    {
        pair_forces(p, ff.material, radius_scaling, pairs, dt, ws);

#pragma omp for schedule(static)
        for (Index b = 0; b < nb; ++b) {
            const Index i = bonds.i[b], j = bonds.j[b];
            Vec3 d = p.x.col(j) - p.x.col(i);
            d[0] += bonds.shift_x[b];
            const double scale = radius_scaling ? (p.radius[i] + p.radius[j]) / 4.0 : 1.0;
            ws.bond_force.col(b) = evaluate(bonds.law, d, d.norm(), bonds.r0[b], scale);
        }

#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 f = Vec3::Zero();
            Vec3 t = Vec3::Zero();
            for (Index k = pairs.owner_begin(i); k < pairs.owner_end(i); ++k) {
                f += ws.pair_force.col(k);
                t += ws.pair_torque_i.col(k);
            }
            for (Index r = pairs.reverse_start[i]; r < pairs.reverse_start[i + 1]; ++r) {
                const Index k = pairs.reverse_pair[r];
                f -= ws.pair_force.col(k);
                t += ws.pair_torque_j.col(k);
            }
            if (!bonds.by_particle_start.empty()) {
                for (Index r = bonds.by_particle_start[i]; r < bonds.by_particle_start[i + 1];
                     ++r) {
                    const Index b = bonds.by_particle[r];
                    if (bonds.i[b] == i)
                        f += ws.bond_force.col(b);
                    else
                        f -= ws.bond_force.col(b);
                }
            }
            const double wall_scale = radius_scaling ? std::numbers::pi * p.radius[i] : 1.0;
            for (const ElasticWall& w : ff.walls)
                f[w.axis] += evaluate(w, p.x(w.axis, i), p.radius[i], wall_scale);
            if (ff.damping > 0.0 && p.inv_mass[i] > 0.0) {
                f -= ff.damping * p.mass[i] * p.v.col(i);
                if (p.inv_inertia[i] > 0.0) t -= ff.damping * p.inertia(i) * p.w.col(i);
            }
            p.f.col(i) = f;
            p.torque.col(i) = t;
        }
    }
}

}  // namespace gouge
