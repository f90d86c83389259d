#include "contact/force_field.hpp"

#include <omp.h>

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

// Owners [lo, hi) of this thread: contiguous, with about equal shares of pairs + particles, so
// that block particles (few pairs) and gouge particles (many) balance. Only the partition
// depends on the thread count; what is computed for each pair does not.
std::pair<Index, Index> owner_range(const PairList& pairs, Index n) {
    const int threads = omp_get_num_threads();
    const int me = omp_get_thread_num();
    const double total = static_cast<double>(pairs.pair_count() + n);
    auto first_at = [&](int t) -> Index {
        if (t >= threads) return n;
        const double target = total * t / threads;
        Index lo = 0, hi = n;  // first i with start[i] + i >= target
        while (lo < hi) {
            const Index mid = lo + (hi - lo) / 2;
            if (static_cast<double>(pairs.start[mid] + mid) < target)
                lo = mid + 1;
            else
                hi = mid;
        }
        return lo;
    };
    return {first_at(me), first_at(me + 1)};
}

template <class Law>
void pair_forces(Particles& p, const std::array<Law, kind_count * kind_count>& material,
                 bool radius_scaling, PairList& pairs, double dt, ForceWorkspace& ws) {
    const auto [lo, hi] = owner_range(pairs, p.size());
    for (Index i = lo; i < hi; ++i) {
        const Vec3 xi = p.x.col(i);
        const Vec3 vi = p.v.col(i);
        const Vec3 wi = p.w.col(i);
        const double ri = p.radius[i];
        Vec3 fi = Vec3::Zero();
        Vec3 ti = Vec3::Zero();
        for (Index k = pairs.owner_begin(i); k < pairs.owner_end(i); ++k) {
            const Index j = pairs.partner[k];
            Vec3 d = p.x.col(j) - xi;
            d[0] += pairs.shift_x[k];
            const double rj = p.radius[j];
            const double sum = ri + rj;
            const double dist2 = d.squaredNorm();
            if (dist2 >= sum * sum) {
                pairs.history[k] = ShearHistory{};
                ws.partner_force.col(k).setZero();
                ws.partner_torque.col(k).setZero();
                ws.pair_state[k] = PairState::apart;
                continue;
            }
            const double dist = std::sqrt(dist2);
            const Vec3 nrm = d * (1.0 / dist);
            // The contact point splits the centre line in the ratio of the radii:
            // it sits at x_i + arm_i = x_j - arm_j.
            const double inv_sum = 1.0 / sum;
            const Vec3 arm_i = (ri * inv_sum) * d;
            const Vec3 arm_j = (rj * inv_sum) * d;
            const Vec3 vrel = vi - p.v.col(j) + wi.cross(arm_i) + Vec3(p.w.col(j)).cross(arm_j);
            const Vec3 vt = vrel - nrm * nrm.dot(vrel);
            const double scale = radius_scaling ? sum * 0.25 : 1.0;
            const ContactForce cf = evaluate(material[pairs.material[k]], nrm, sum - dist, vt, dt,
                                             scale, pairs.history[k]);
            const Vec3 force = cf.normal + cf.tangential;
            fi += force;
            ti += arm_i.cross(cf.tangential);
            ws.partner_force.col(k) = -force;
            ws.partner_torque.col(k) = arm_j.cross(cf.tangential);
            ws.pair_state[k] = pairs.history[k].sliding ? PairState::slipping : PairState::sticking;
        }
        p.f.col(i) = fi;
        p.torque.col(i) = ti;
    }
}

}  // namespace

void size_workspace(const PairList& pairs, const Bonds& bonds, ForceWorkspace& ws) {
    const Index np = pairs.pair_count();
    if (ws.partner_force.cols() != np) {
        ws.partner_force.resize(3, np);
        ws.partner_torque.resize(3, np);
        ws.pair_state.resize(np);
    }
    if (ws.bond_force.cols() != bonds.size()) ws.bond_force.resize(3, bonds.size());
}

void pair_and_bond_phase(Particles& p, const ForceField& ff, const Bonds& bonds, PairList& pairs,
                         double dt, ForceWorkspace& ws) {
    const bool radius_scaling = ff.scaling == StiffnessScaling::radius;
    const Index nb = bonds.size();
#pragma omp for schedule(static) nowait
    for (Index b = 0; b < nb; ++b) {
        const Index i = bonds.i[b], j = bonds.j[b];
        Vec3 d = p.x.col(j) - p.x.col(i);
        d[0] += bonds.shift_x[b];
        const double scale = radius_scaling ? (p.radius[i] + p.radius[j]) * 0.25 : 1.0;
        ws.bond_force.col(b) = evaluate(bonds.law, d, d.norm(), bonds.r0[b], scale);
    }
    pair_forces(p, ff.material, radius_scaling, pairs, dt, ws);
}

void gather_particle(Index i, Particles& p, const ForceField& ff, const Bonds& bonds,
                     const PairList& pairs, const ForceWorkspace& ws) {
    Vec3 f = p.f.col(i);  // the owner's own sum, from pair_and_bond_phase
    Vec3 t = p.torque.col(i);
    for (Index r = pairs.reverse_start[i]; r < pairs.reverse_start[i + 1]; ++r) {
        const Index k = pairs.reverse_pair[r];
        f += ws.partner_force.col(k);
        t += ws.partner_torque.col(k);
    }
    if (!bonds.by_particle_start.empty()) {
        for (Index r = bonds.by_particle_start[i]; r < bonds.by_particle_start[i + 1]; ++r) {
            const Index b = bonds.by_particle[r];
            if (bonds.i[b] == i)
                f += ws.bond_force.col(b);
            else
                f -= ws.bond_force.col(b);
        }
    }
    const bool radius_scaling = ff.scaling == StiffnessScaling::radius;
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

void compute_forces(Particles& p, const ForceField& ff, const Bonds& bonds, PairList& pairs,
                    double dt, ForceWorkspace& ws) {
    const Index n = p.size();
    size_workspace(pairs, bonds, ws);
#pragma omp parallel
    {
        pair_and_bond_phase(p, ff, bonds, pairs, dt, ws);
#pragma omp barrier
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) gather_particle(i, p, ff, bonds, pairs, ws);
    }
}

}  // namespace gouge
