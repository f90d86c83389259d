#include "observe/observables.hpp"

#include "observe/contact_groups.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace gouge {

std::vector<std::string> observable_names() {
    return {"time",
            "step",
            "mu",
            "shear_stress",
            "normal_stress",
            "kinetic_energy",
            "slip_stick_ratio",
            "slipping",
            "sticking",
            "contacts",
            "thickness",
            "drive_x",
            "drive_y",
            "kinetic_energy_bulk",
            "substrate_shear_stress",
            "substrate_normal_stress",
            "gouge_thickness",
            "slip_stick_ratio_gouge_gouge",
            "slip_stick_ratio_gouge_hcp",
            "slip_stick_ratio_gouge_roughness",
            "slip_stick_ratio_gouge_block"};
}

double gouge_layer_thickness(const Particles& p) {
    // Two passes in particle order: the mean, then the spread about it. The centres of a layer of
    // spheres fill it to a radius from each face: the width of the centres plus twice the mean
    // radius.
    double sum = 0, radii = 0;
    Index n = 0;
    for (Index i = 0; i < p.size(); ++i)
        if (p.group[i].kind == Kind::gouge) sum += p.x(1, i), radii += p.radius[i], ++n;
    if (n < 2) return std::numeric_limits<double>::quiet_NaN();
    const double mean = sum / static_cast<double>(n);
    double squares = 0;
    for (Index i = 0; i < p.size(); ++i)
        if (p.group[i].kind == Kind::gouge) squares += (p.x(1, i) - mean) * (p.x(1, i) - mean);
    return std::sqrt(12.0 * squares / static_cast<double>(n)) +
           2.0 * radii / static_cast<double>(n);
}

GougeKineticEnergy gouge_kinetic_energies(const Particles& p) {
    // Each gouge particle's K once; the total sums them in particle order. The largest few are
    // kept by index (the smaller index first among equals), and the bulk sums the rest, also in
    // particle order.
    struct Top {
        double k;
        Index i;
    };
    std::array<Top, kinetic_energy_bulk_excluded> top;
    top.fill({-1.0, -1});
    thread_local std::vector<double> k_of;
    thread_local std::vector<Index> gouge;
    k_of.clear();
    gouge.clear();
    GougeKineticEnergy out;
    for (Index i = 0; i < p.size(); ++i) {
        if (p.group[i].kind != Kind::gouge) continue;
        const double k = 0.5 * p.mass[i] * p.v.col(i).squaredNorm() +
                         0.5 * p.inertia(i) * p.w.col(i).squaredNorm();
        out.total += k;
        k_of.push_back(k);
        gouge.push_back(i);
        if (k <= top.back().k) continue;
        top.back() = {k, i};
        for (size_t r = top.size() - 1; r > 0 && top[r].k > top[r - 1].k; --r)
            std::swap(top[r], top[r - 1]);
    }
    for (size_t g = 0; g < gouge.size(); ++g) {
        const Index i = gouge[g];
        if (std::none_of(top.begin(), top.end(), [i](const Top& t) { return t.i == i; }))
            out.bulk += k_of[g];
    }
    return out;
}

double gouge_kinetic_energy(const Particles& p) {
    return gouge_kinetic_energies(p).total;
}

double gouge_kinetic_energy_bulk(const Particles& p) {
    return gouge_kinetic_energies(p).bulk;
}

double free_kinetic_energy(const Particles& p) {
    double k = 0.0;
    for (Index i = 0; i < p.size(); ++i) {
        if (p.inv_mass[i] == 0.0) continue;
        k += 0.5 * p.mass[i] * p.v.col(i).squaredNorm() +
             0.5 * p.inertia(i) * p.w.col(i).squaredNorm() * (p.inv_inertia[i] > 0 ? 1 : 0);
    }
    return k;
}

double elastic_energy(const Particles& p, const ForceField& ff, const Bonds& bonds,
                      const PairList& pairs) {
    const bool radius = ff.scaling == StiffnessScaling::radius;
    double e = 0.0;
    for (Index i = 0; i < p.size(); ++i) {
        for (Index k = pairs.owner_begin(i); k < pairs.owner_end(i); ++k) {
            const Index j = pairs.partner[k];
            Vec3 d = p.x.col(j) - p.x.col(i);
            d[0] += pairs.shift_x[k];
            const double sum = p.radius[i] + p.radius[j];
            const double delta = sum - d.norm();
            if (delta <= 0) continue;
            const double kn = ff.material[pairs.material[k]].kn * (radius ? sum / 4.0 : 1.0);
            e += 0.5 * kn * delta * delta;
        }
        for (const ElasticWall& w : ff.walls) {
            const double overlap = p.radius[i] - w.side * (p.x(w.axis, i) - w.position);
            if (overlap > 0)
                e +=
                    0.5 * w.k * (radius ? std::numbers::pi * p.radius[i] : 1.0) * overlap * overlap;
        }
    }
    for (Index b = 0; b < bonds.size(); ++b) {
        Vec3 d = p.x.col(bonds.j[b]) - p.x.col(bonds.i[b]);
        d[0] += bonds.shift_x[b];
        const double s = d.norm() - bonds.r0[b];
        const double scale = radius ? (p.radius[bonds.i[b]] + p.radius[bonds.j[b]]) / 4.0 : 1.0;
        e += 0.5 * bonds.law.kr * scale * s * s;
    }
    return e;
}

std::vector<double> sample_observables(double t, std::int64_t step, const Particles& p,
                                       const PairList& pairs, const ForceWorkspace& ws,
                                       const std::vector<BoundarySet>& sets,
                                       const ObservableConfig& cfg) {
    return sample_observables(t, step, p, count_contacts(pairs, ws), sets, cfg);
}

std::vector<double> sample_observables(double t, std::int64_t step, const Particles& p,
                                       const ContactCounts& counts,
                                       const std::vector<BoundarySet>& sets,
                                       const ObservableConfig& cfg) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double tau = nan, sigma = nan, mu = nan, thickness = nan, drive_x = nan, drive_y = nan;
    double tau_substrate = nan, sigma_substrate = nan;
    if (cfg.stress_set >= 0) {
        const BoundarySet& top = sets[cfg.stress_set];
        const Vec3 f = top.total_force(p);
        tau = -f[0] / cfg.area;
        sigma = f[1] / cfg.area;
        mu = sigma != 0.0 ? tau / sigma : nan;
        const Vec3 o = top.offset(t);
        drive_x = o[0];
        drive_y = o[1];
        if (cfg.bottom_set >= 0)
            thickness = top.mean_position(p)[1] - sets[cfg.bottom_set].mean_position(p)[1];
    }
    if (cfg.bottom_set >= 0) {
        // The same from the substrate's side: the system pushes it in -Y and drags it in +X.
        const Vec3 f = sets[cfg.bottom_set].total_force(p);
        tau_substrate = f[0] / cfg.area;
        sigma_substrate = -f[1] / cfg.area;
    }
    // Touching pairs, and among those with a gouge particle the slipping and the sticking ones
    // (an unknown state counts as sticking), in all and per interaction group: integer counts per
    // pair of kinds, exact in any order (count_contacts: one branch-free pass over the pairs).
    const SlipStickCount gouge = counts.with_gouge();
    const std::int64_t slipping = gouge.slipping, sticking = gouge.sticking;
    const std::int64_t contacts = counts.contacts();
    const double ratio = sticking > 0 ? static_cast<double>(slipping) / sticking : nan;
    const GougeKineticEnergy k = gouge_kinetic_energies(p);
    const ContactGroupCounts groups = counts.groups();
    return {t,
            static_cast<double>(step),
            mu,
            tau,
            sigma,
            k.total,
            ratio,
            static_cast<double>(slipping),
            static_cast<double>(sticking),
            static_cast<double>(contacts),
            thickness,
            drive_x,
            drive_y,
            k.bulk,
            tau_substrate,
            sigma_substrate,
            gouge_layer_thickness(p),
            groups[0].ratio(),
            groups[1].ratio(),
            groups[2].ratio(),
            groups[3].ratio()};
}

}  // namespace gouge
