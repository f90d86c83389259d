#include "scene/sheared_layer.hpp"

#include "contact/bonds.hpp"
#include "core/errors.hpp"
#include "scene/space_filling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gouge {

namespace {

struct Placed {
    Vec3 x;
    double r;
    Group g;
};

// HCP sheets of unit spheres; `sheet_y` are the sheet centres in stacking order, `first_b`
// whether the first sheet is a B sheet.
void hcp_sheets(const ShearedLayerSpec& s, const std::vector<double>& sheet_y, bool first_b,
                Block block, std::vector<Placed>& out) {
    const int per_row = static_cast<int>(std::lround(s.lx / 2.0));
    const double row_dz = std::sqrt(3.0);
    for (size_t k = 0; k < sheet_y.size(); ++k) {
        const bool b = (k % 2 == 1) != first_b;
        const double x_shift = b ? 1.0 : 0.0, z_shift = b ? row_dz / 3.0 : 0.0;
        for (int row = 0;; ++row) {
            const double z = 1.0 + row * row_dz + z_shift;
            if (z + 1.0 > s.lz + 1e-9) break;
            const double row_x = (row % 2 == 1 ? 1.0 : 0.0) + x_shift;
            for (int i = 0; i < per_row; ++i) {
                double x = row_x + 2.0 * i;
                x -= s.lx * std::floor(x / s.lx);
                out.push_back({Vec3(x, sheet_y[k], z), 1.0, Group{Kind::hcp, block}});
            }
        }
    }
}

SphereSet as_set(const std::vector<Placed>& placed) {
    SphereSet s;
    for (const Placed& p : placed) s.x.push_back(p.x), s.r.push_back(p.r);
    return s;
}

}  // namespace

SizeDistribution size_distribution(const std::string& name, const std::vector<double>& radii,
                                   double lo, double hi, int bins) {
    SizeDistribution d;
    d.name = name;
    d.count = radii.size();
    if (radii.empty()) return d;
    d.rmin = *std::min_element(radii.begin(), radii.end());
    d.rmax = *std::max_element(radii.begin(), radii.end());
    double sum = 0;
    for (double r : radii) sum += r;
    d.mean = sum / radii.size();
    d.counts.assign(bins, 0);
    for (int b = 0; b <= bins; ++b) d.edges.push_back(lo + (hi - lo) * b / bins);
    for (double r : radii) {
        const int b = std::clamp(static_cast<int>((r - lo) / (hi - lo) * bins), 0, bins - 1);
        ++d.counts[b];
    }
    return d;
}

double estimated_particle_count(const ShearedLayerSpec& s) {
    // Mean sphere volume of radii uniform in [lo, hi]: (4/3) pi <r^3>, <r^3> = (hi^4 - lo^4) /
    // (4 (hi - lo)).
    auto mean_volume = [](double lo, double hi) {
        const double r3 =
            hi > lo ? (hi * hi * hi * hi - lo * lo * lo * lo) / (4.0 * (hi - lo)) : lo * lo * lo;
        return 4.0 / 3.0 * std::numbers::pi * r3;
    };
    const double hcp = 2.0 * s.hcp_sheets * (s.lx / 2.0) * (s.lz / std::sqrt(3.0) + 1.0);
    const double band = 0.65 * s.lx * s.lz;
    return hcp +
           2.0 * band * (s.roughness_thickness + 1.0) /
               mean_volume(s.roughness_rmin, s.roughness_rmax) +
           band * s.gouge_thickness / mean_volume(s.gouge_rmin, s.gouge_rmax);
}

Particles generate_sheared_layer(const ShearedLayerSpec& s, ShearedLayerReport* report) {
    if (std::abs(s.lx / 2.0 - std::round(s.lx / 2.0)) > 1e-9)
        throw ConfigError("generate: lx = " + std::to_string(s.lx) +
                          " must be an even number (rows of unit spheres fill it exactly)");
    if (s.lz < 2.0 + std::sqrt(3.0) - 1e-9)
        throw ConfigError("generate: lz = " + std::to_string(s.lz) +
                          " must hold at least two HCP rows (>= 2 + sqrt(3))");
    const double sheet_dy = 2.0 * std::sqrt(2.0 / 3.0);
    const double hcp_thickness = 2.0 + (s.hcp_sheets - 1) * sheet_dy;

    // Y layout, bottom to top.
    const double sub_hcp_top = hcp_thickness;
    const double sub_rough_top = sub_hcp_top + s.roughness_thickness;
    const double drv_rough_bottom = sub_rough_top + s.gouge_thickness;
    const double drv_hcp_bottom = drv_rough_bottom + s.roughness_thickness;

    std::vector<Placed> all;
    std::vector<double> sub_y, drv_y;
    for (int k = 0; k < s.hcp_sheets; ++k) {
        sub_y.push_back(1.0 + k * sheet_dy);
        drv_y.push_back(drv_hcp_bottom + 1.0 + k * sheet_dy);
    }
    // Mirror stacking: the sheet facing the gouge is an A sheet in both blocks.
    std::reverse(sub_y.begin(), sub_y.end());
    hcp_sheets(s, sub_y, false, Block::substrate, all);
    hcp_sheets(s, drv_y, false, Block::driver, all);
    const size_t hcp = all.size();

    InsertionRegion rough;
    rough.lx = s.lx;
    rough.lz = s.lz;
    rough.rmin = s.roughness_rmin;
    rough.rmax = s.roughness_rmax;
    InsertionOptions bonded;  // block particles must all touch: gap filling only
    bonded.random_phase = false;
    bonded.max_failures = s.max_failures;

    rough.y_lo = sub_hcp_top - 1.0;  // may sink into the dimples of the HCP surface
    rough.y_hi = sub_rough_top;
    bonded.seed = s.seed * 4 + 1;
    {
        const SphereSet sub = insert_spheres(as_set(all), rough, bonded);
        for (size_t i = 0; i < sub.size(); ++i)
            all.push_back({sub.x[i], sub.r[i], Group{Kind::roughness, Block::substrate}});
    }
    rough.y_lo = drv_rough_bottom;
    rough.y_hi = drv_hcp_bottom + 1.0;
    bonded.seed = s.seed * 4 + 2;
    {
        const SphereSet drv = insert_spheres(as_set(all), rough, bonded);
        for (size_t i = 0; i < drv.size(); ++i)
            all.push_back({drv.x[i], drv.r[i], Group{Kind::roughness, Block::driver}});
    }

    InsertionRegion gouge;
    gouge.lx = s.lx;
    gouge.lz = s.lz;
    gouge.rmin = s.gouge_rmin;
    gouge.rmax = s.gouge_rmax;
    gouge.y_lo = sub_rough_top - s.roughness_rmax;  // fills the roughness valleys too
    gouge.y_hi = drv_rough_bottom + s.roughness_rmax;
    InsertionOptions free;
    free.max_failures = s.max_failures;
    free.seed = s.seed * 4 + 3;
    const SphereSet g = insert_spheres(as_set(all), gouge, free);
    for (size_t i = 0; i < g.size(); ++i)
        all.push_back({g.x[i], g.r[i], Group{Kind::gouge, Block::none}});

    // A roughness particle needs three bonds (a touching Z wall counts as one) to be held in its
    // block; the few that fell into a pocket with fewer are removed, repeatedly.
    const size_t before_pruning = all.size();
    for (bool changed = true; changed;) {
        changed = false;
        Particles tmp;
        tmp.resize(static_cast<Index>(all.size()));
        for (Index i = 0; i < tmp.size(); ++i)
            tmp.x.col(i) = all[i].x, tmp.radius[i] = all[i].r, tmp.group[i] = all[i].g;
        const Bonds bonds = make_bonds(tmp, Box{true, s.lx}, s.bond_tolerance, 1.0);
        std::vector<int> count(all.size(), 0);
        for (Index b = 0; b < bonds.size(); ++b) ++count[bonds.i[b]], ++count[bonds.j[b]];
        std::vector<Placed> kept;
        for (size_t i = 0; i < all.size(); ++i) {
            const Placed& q = all[i];
            const bool on_wall = q.x[2] - q.r < 1e-6 || q.x[2] + q.r > s.lz - 1e-6;
            if (q.g.kind == Kind::roughness && count[i] + (on_wall ? 1 : 0) < 3) {
                changed = true;
                continue;
            }
            kept.push_back(q);
        }
        all.swap(kept);
    }
    const size_t pruned = before_pruning - all.size();

    // Ids bottom to top (stable, independent of insertion order within a height).
    std::stable_sort(all.begin(), all.end(),
                     [](const Placed& a, const Placed& b) { return a.x[1] < b.x[1]; });
    Particles p;
    p.resize(static_cast<Index>(all.size()));
    for (Index i = 0; i < p.size(); ++i) {
        p.id[i] = i + 1;
        p.x.col(i) = all[i].x;
        p.radius[i] = all[i].r;
        p.group[i] = all[i].g;
    }
    set_mass_from_density(p, 1.0);

    if (report) {
        report->hcp = hcp;
        report->roughness = 0;
        for (const Placed& q : all) report->roughness += q.g.kind == Kind::roughness ? 1 : 0;
        report->roughness_pruned = pruned;
        report->gouge = g.size();
        std::vector<double> rr, gr;
        double gouge_volume = 0;
        for (const Placed& q : all) {
            if (q.g.kind == Kind::roughness) rr.push_back(q.r);
            if (q.g.kind == Kind::gouge) {
                gr.push_back(q.r);
                gouge_volume += 4.0 / 3.0 * std::numbers::pi * q.r * q.r * q.r;
            }
        }
        report->gouge_packing_fraction = gouge_volume / (s.lx * s.lz * s.gouge_thickness);
        report->substrate_top = sub_rough_top;
        report->driver_bottom = drv_rough_bottom;
        report->roughness_psd =
            size_distribution("roughness", rr, s.roughness_rmin, s.roughness_rmax, 14);
        report->gouge_psd = size_distribution("gouge", gr, s.gouge_rmin, s.gouge_rmax, 10);
    }
    return p;
}

}  // namespace gouge
