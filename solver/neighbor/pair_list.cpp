#include "neighbor/pair_list.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace gouge {

bool PairExclusions::excluded(Index i, Index j) const {
    if (!ghost.empty() && ghost[static_cast<size_t>(i)] != 0 && ghost[static_cast<size_t>(j)] != 0)
        return true;
    if (!body.empty() && body[static_cast<size_t>(i)] != 0 &&
        body[static_cast<size_t>(i)] == body[static_cast<size_t>(j)])
        return true;
    if (start.empty()) return false;
    const auto b = partner.begin() + start[i];
    const auto e = partner.begin() + start[i + 1];
    return std::binary_search(b, e, j);
}

namespace {

struct CellGrid {
    int nx = 1, ny = 1, nz = 1;
    double lo[3] = {0, 0, 0};
    double size[3] = {1, 1, 1};
    bool periodic_x = false;
    double lx = 0.0;
    std::vector<Index> cell_start;  // size cells + 1
    std::vector<Index> cell_items;  // particles sorted by cell, ascending index within a cell

    int cells() const { return nx * ny * nz; }
    int flat(int cx, int cy, int cz) const { return (cz * ny + cy) * nx + cx; }

    int coord(int axis, double c) const {
        if (axis == 0 && periodic_x) {
            double u = c - lx * std::floor(c / lx);
            int k = static_cast<int>(u / size[0]);
            return std::clamp(k, 0, nx - 1);
        }
        const int n = axis == 0 ? nx : axis == 1 ? ny : nz;
        int k = static_cast<int>((c - lo[axis]) / size[axis]);
        return std::clamp(k, 0, n - 1);
    }
};

CellGrid make_grid(const Particles& p, const Mat3X& x, const Box& box, double cutoff) {
    CellGrid g;
    g.periodic_x = box.periodic_x;
    g.lx = box.lx;
    const Index n = p.size();
    Eigen::Vector3d lo = x.rowwise().minCoeff();
    Eigen::Vector3d hi = x.rowwise().maxCoeff();
    // Cells at least one cutoff wide, as many as that allows, up to ~4 per particle in all (a
    // cap per axis alone made a long periodic box of a million particles put ~6x too many
    // particles in each cell: the build grew much faster than n).
    int dims[3];
    double extent[3];
    for (int a = 0; a < 3; ++a) {
        extent[a] = hi[a] - lo[a];
        if (a == 0 && box.periodic_x) {
            lo[0] = 0.0;
            extent[a] = box.lx;
        }
        const double fit = std::floor(extent[a] / cutoff);  // may be huge for a blown-up state
        dims[a] = static_cast<int>(std::clamp(fit, 1.0, 65536.0));
    }
    const double max_cells = std::max(64.0, 4.0 * static_cast<double>(n));
    while (static_cast<double>(dims[0]) * dims[1] * dims[2] > max_cells) {
        int widest = -1;  // halve the widest axis that can be (periodic X keeps >= 3 cells)
        for (int a = 0; a < 3; ++a) {
            const int floor_cells = a == 0 && box.periodic_x ? 3 : 1;
            if (dims[a] / 2 >= floor_cells && (widest < 0 || dims[a] > dims[widest])) widest = a;
        }
        if (widest < 0) break;
        dims[widest] /= 2;
    }
    for (int a = 0; a < 3; ++a) {
        g.lo[a] = lo[a];
        g.size[a] = dims[a] > 1 ? extent[a] / dims[a] : std::max(extent[a], cutoff);
    }
    if (box.periodic_x && dims[0] < 3)
        throw ConfigError("box: lx = " + std::to_string(box.lx) +
                          " must be at least 3 neighbour cutoffs (" + std::to_string(3 * cutoff) +
                          ") for the periodic pair search");
    g.nx = dims[0];
    g.ny = dims[1];
    g.nz = dims[2];
    std::vector<int> cell_of(n);
    std::vector<Index> count(g.cells() + 1, 0);
    for (Index i = 0; i < n; ++i) {
        cell_of[i] = g.flat(g.coord(0, x(0, i)), g.coord(1, x(1, i)), g.coord(2, x(2, i)));
        ++count[cell_of[i] + 1];
    }
    std::partial_sum(count.begin(), count.end(), count.begin());
    g.cell_start = count;
    g.cell_items.resize(n);
    for (Index i = 0; i < n; ++i) g.cell_items[count[cell_of[i]]++] = i;
    return g;
}

}  // namespace

void build_pair_list(const Particles& p, const Mat3X& x, const Box& box, double skin,
                     const PairExclusions& exclusions, const PairList& old, PairList& out) {
    const Index n = p.size();
    const double rmax = n > 0 ? p.radius.maxCoeff() : 0.0;
    const double cutoff = 2.0 * rmax + skin;
    out.skin = skin;
    out.builds = old.builds + 1;
    out.x_at_build = x;
    out.start.assign(n + 1, 0);
    if (n == 0) {
        out.partner.clear();
        out.owner.clear();
        out.shift_x.clear();
        out.material.clear();
        out.history.clear();
        out.reverse_start.assign(1, 0);
        out.reverse_pair.clear();
        return;
    }
    const CellGrid g = make_grid(p, x, box, cutoff);

    // Visits the candidates of owner i (partners j > i) in ascending j.
    auto for_partners = [&](Index i, std::vector<std::pair<Index, double>>& found) {
        found.clear();
        const int cx = g.coord(0, x(0, i)), cy = g.coord(1, x(1, i)), cz = g.coord(2, x(2, i));
        for (int dz = -1; dz <= 1; ++dz) {
            const int z = cz + dz;
            if (z < 0 || z >= g.nz) continue;
            for (int dy = -1; dy <= 1; ++dy) {
                const int y = cy + dy;
                if (y < 0 || y >= g.ny) continue;
                for (int dx = -1; dx <= 1; ++dx) {
                    int xc = cx + dx;
                    if (g.periodic_x) {
                        xc = (xc + g.nx) % g.nx;
                    } else if (xc < 0 || xc >= g.nx) {
                        continue;
                    }
                    const int c = g.flat(xc, y, z);
                    for (Index k = g.cell_start[c]; k < g.cell_start[c + 1]; ++k) {
                        const Index j = g.cell_items[k];
                        if (j <= i) continue;
                        double ddx = x(0, j) - x(0, i);
                        double shift = 0.0;
                        if (g.periodic_x) shift = -box.lx * std::round(ddx / box.lx);
                        ddx += shift;
                        const double ddy = x(1, j) - x(1, i), ddz = x(2, j) - x(2, i);
                        const double reach = p.radius[i] + p.radius[j] + skin;
                        if (ddx * ddx + ddy * ddy + ddz * ddz >= reach * reach) continue;
                        if (exclusions.excluded(i, j)) continue;
                        found.emplace_back(j, shift);
                    }
                }
            }
        }
        std::sort(found.begin(), found.end());
    };

    // Two passes (count, fill) so that the list is the same whatever the thread count.
    std::vector<Index> count(n, 0);
#pragma omp parallel
    {
        std::vector<std::pair<Index, double>> found;
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) {
            for_partners(i, found);
            count[i] = static_cast<Index>(found.size());
        }
    }
    for (Index i = 0; i < n; ++i) out.start[i + 1] = out.start[i] + count[i];
    const Index pairs = out.start[n];
    out.partner.resize(pairs);
    out.owner.resize(pairs);
    out.shift_x.resize(pairs);
    out.material.resize(pairs);
    out.history.assign(pairs, ShearHistory{});
    const bool have_old = old.start.size() == static_cast<size_t>(n + 1);
#pragma omp parallel
    {
        std::vector<std::pair<Index, double>> found;
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) {
            for_partners(i, found);
            Index k = out.start[i];
            for (const auto& [j, shift] : found) {
                out.partner[k] = j;
                out.owner[k] = i;
                out.shift_x[k] = shift;
                out.material[k] = material_row(p.group[i].kind, p.group[j].kind);
                if (have_old) {
                    const auto b = old.partner.begin() + old.start[i];
                    const auto e = old.partner.begin() + old.start[i + 1];
                    const auto it = std::lower_bound(b, e, j);
                    if (it != e && *it == j) out.history[k] = old.history[it - old.partner.begin()];
                }
                ++k;
            }
        }
    }

    // Reverse index: for each particle, the pairs in which it is the partner, ascending.
    out.reverse_start.assign(n + 1, 0);
    for (Index k = 0; k < pairs; ++k) ++out.reverse_start[out.partner[k] + 1];
    std::partial_sum(out.reverse_start.begin(), out.reverse_start.end(), out.reverse_start.begin());
    out.reverse_pair.resize(pairs);
    std::vector<Index> fill(out.reverse_start.begin(), out.reverse_start.end() - 1);
    for (Index k = 0; k < pairs; ++k) out.reverse_pair[fill[out.partner[k]]++] = k;
}

}  // namespace gouge
