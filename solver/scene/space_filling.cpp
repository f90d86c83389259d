#include "scene/space_filling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace gouge {

namespace {

// Uniform grid over the X-periodic slab for overlap and nearest-neighbour queries.
class Grid {
public:
    Grid(const InsertionRegion& reg, double cell, double y_lo, double y_hi)
        : lx_(reg.lx), y_lo_(y_lo), cell_(cell) {
        nx_ = std::max(1, static_cast<int>(std::floor(reg.lx / cell)));
        cx_ = reg.lx / nx_;
        ny_ = std::max(1, static_cast<int>(std::ceil((y_hi - y_lo) / cell)));
        nz_ = std::max(1, static_cast<int>(std::ceil(reg.lz / cell)));
        cells_.resize(static_cast<size_t>(nx_) * ny_ * nz_);
    }
    void add(const Vec3& x, double r, int index) {
        cells_[flat(ix(x[0]), iy(x[1]), iz(x[2]))].push_back(index);
        (void)r;
    }
    // Calls f(index) for every sphere in the 3x3x3 block of cells around x.
    template <class F> void near(const Vec3& x, F&& f) const {
        const int cx = ix(x[0]), cy = iy(x[1]), cz = iz(x[2]);
        for (int dz = -1; dz <= 1; ++dz) {
            const int z = cz + dz;
            if (z < 0 || z >= nz_) continue;
            for (int dy = -1; dy <= 1; ++dy) {
                const int y = cy + dy;
                if (y < 0 || y >= ny_) continue;
                for (int dx = -1; dx <= (nx_ >= 3 ? 1 : nx_ - 2); ++dx) {
                    const int xc = ((cx + dx) % nx_ + nx_) % nx_;
                    for (int k : cells_[flat(xc, y, z)]) f(k);
                }
            }
        }
    }
    double wrap_dx(double dx) const { return dx - lx_ * std::round(dx / lx_); }

private:
    int ix(double x) const {
        const double u = x - lx_ * std::floor(x / lx_);
        return std::clamp(static_cast<int>(u / cx_), 0, nx_ - 1);
    }
    int iy(double y) const { return std::clamp(static_cast<int>((y - y_lo_) / cell_), 0, ny_ - 1); }
    int iz(double z) const { return std::clamp(static_cast<int>(z / cell_), 0, nz_ - 1); }
    size_t flat(int x, int y, int z) const { return (static_cast<size_t>(z) * ny_ + y) * nx_ + x; }
    double lx_, y_lo_, cell_, cx_ = 1;
    int nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::vector<int>> cells_;
};

struct Packing {
    const InsertionRegion& reg;
    Grid grid;
    std::vector<Vec3> x;
    std::vector<double> r;
    static constexpr double eps = 1e-9;  // tangency tolerance

    Packing(const InsertionRegion& region, double cell, double y_lo, double y_hi)
        : reg(region), grid(region, cell, y_lo, y_hi) {}

    void add(const Vec3& c, double radius) {
        grid.add(c, radius, static_cast<int>(r.size()));
        x.push_back(c);
        r.push_back(radius);
    }
    Vec3 delta(const Vec3& from, const Vec3& to) const {
        Vec3 d = to - from;
        d[0] = grid.wrap_dx(d[0]);
        return d;
    }
    bool inside(const Vec3& c, double radius) const {
        return c[2] - radius >= -eps && c[2] + radius <= reg.lz + eps &&
               c[1] - radius >= reg.y_lo - eps && c[1] + radius <= reg.y_hi + eps;
    }
    bool fits(const Vec3& c, double radius) const {
        if (!inside(c, radius)) return false;
        bool ok = true;
        grid.near(c, [&](int k) {
            if (ok && delta(c, x[k]).norm() < radius + r[k] - eps) ok = false;
        });
        return ok;
    }
    // The `count` spheres whose surfaces are nearest to point c.
    std::vector<int> nearest(const Vec3& c, size_t count) const {
        std::vector<std::pair<double, int>> cand;
        grid.near(c, [&](int k) { cand.emplace_back(delta(c, x[k]).norm() - r[k], k); });
        const size_t n = std::min(count, cand.size());
        std::partial_sort(cand.begin(), cand.begin() + n, cand.end());
        std::vector<int> out;
        for (size_t k = 0; k < n; ++k) out.push_back(cand[k].second);
        return out;
    }
};

// Centres at distance ra, rb, rc from points a, b, c (trilateration): zero, one or two points.
int trilaterate(const Vec3& a, const Vec3& b, const Vec3& c, double ra, double rb, double rc,
                std::array<Vec3, 2>& out) {
    const Vec3 ab = b - a, ac = c - a;
    const double d = ab.norm();
    if (d < 1e-12) return 0;
    const Vec3 ex = ab / d;
    const double i = ex.dot(ac);
    Vec3 ey = ac - i * ex;
    const double ey_norm = ey.norm();
    if (ey_norm < 1e-12) return 0;
    ey /= ey_norm;
    const Vec3 ez = ex.cross(ey);
    const double j = ey.dot(ac);
    const double px = (ra * ra - rb * rb + d * d) / (2 * d);
    const double py = (ra * ra - rc * rc + i * i + j * j) / (2 * j) - i / j * px;
    const double h2 = ra * ra - px * px - py * py;
    if (h2 < 0) return 0;
    const double h = std::sqrt(h2);
    out[0] = a + px * ex + py * ey + h * ez;
    out[1] = a + px * ex + py * ey - h * ez;
    return h > 0 ? 2 : 1;
}

// Centres in the plane z = zc at distance ra from a and rb from b: zero, one or two points.
int bilaterate_in_plane(const Vec3& a, const Vec3& b, double zc, double ra, double rb,
                        std::array<Vec3, 2>& out) {
    const double ha2 = ra * ra - (a[2] - zc) * (a[2] - zc);
    const double hb2 = rb * rb - (b[2] - zc) * (b[2] - zc);
    if (ha2 < 0 || hb2 < 0) return 0;
    const double Ra = std::sqrt(ha2), Rb = std::sqrt(hb2);
    const Eigen::Vector2d pa(a[0], a[1]), pb(b[0], b[1]);
    const Eigen::Vector2d d = pb - pa;
    const double dist = d.norm();
    if (dist < 1e-12 || dist > Ra + Rb || dist < std::abs(Ra - Rb)) return 0;
    const double along = (Ra * Ra - Rb * Rb + dist * dist) / (2 * dist);
    const double h = std::sqrt(std::max(0.0, Ra * Ra - along * along));
    const Eigen::Vector2d base = pa + along * d / dist;
    const Eigen::Vector2d perp(-d[1] / dist, d[0] / dist);
    const Eigen::Vector2d s0 = base + h * perp, s1 = base - h * perp;
    out[0] = Vec3(s0[0], s0[1], zc);
    out[1] = Vec3(s1[0], s1[1], zc);
    return 2;
}

}  // namespace

SphereSet insert_spheres(const SphereSet& fixed, const InsertionRegion& reg,
                         const InsertionOptions& opt) {
    // The grid spans the band plus one large sphere on either side (fixed neighbours).
    double fixed_rmax = 0;
    for (double rr : fixed.r) fixed_rmax = std::max(fixed_rmax, rr);
    const double cell = std::max(2 * reg.rmax, reg.rmax + fixed_rmax);
    Packing pk(reg, cell, reg.y_lo - 2 * cell, reg.y_hi + 2 * cell);
    for (size_t k = 0; k < fixed.size(); ++k) {
        if (fixed.x[k][1] + fixed.r[k] < reg.y_lo - cell ||
            fixed.x[k][1] - fixed.r[k] > reg.y_hi + cell)
            continue;  // too far to matter
        pk.add(fixed.x[k], fixed.r[k]);
    }
    const size_t first_new = pk.r.size();

    std::mt19937_64 rng(opt.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto radius = [&] { return reg.rmin + (reg.rmax - reg.rmin) * unit(rng); };
    auto random_point = [&](double rad) {
        return Vec3(reg.lx * unit(rng),
                    reg.y_lo + rad + (reg.y_hi - reg.y_lo - 2 * rad) * unit(rng),
                    rad + (reg.lz - 2 * rad) * unit(rng));
    };

    if (opt.random_phase) {
        for (int fails = 0; fails < opt.max_failures;) {
            const double rad = radius();
            const Vec3 c = random_point(rad);
            if (pk.fits(c, rad))
                pk.add(c, rad), fails = 0;
            else
                ++fails;
        }
    }

    // Gap filling: a sphere tangent to three neighbours near a random point, or to two
    // neighbours and a Z wall. Gaps favour small spheres, so the radius is drawn from the bin of
    // the radius range that lags furthest behind a uniform distribution of the spheres inserted
    // so far; when it does not fit, the next-most-lagging bins are tried, but no bin may run
    // ahead of 1.5 x the mean: a quasi-uniform PSD, as in the paper's Fig. 2.
    constexpr int bins = 10;
    std::array<size_t, bins> in_bin{};
    const auto bin_of = [&](double rad) {
        return std::clamp(static_cast<int>((rad - reg.rmin) / (reg.rmax - reg.rmin) * bins), 0,
                          bins - 1);
    };
    for (size_t k = first_new; k < pk.r.size(); ++k) ++in_bin[bin_of(pk.r[k])];
    std::array<Vec3, 2> sol;
    auto try_place = [&](const Vec3& p, const std::vector<int>& nn, double rad) {
        std::array<Vec3, 4> q;  // neighbour positions unwrapped around p
        for (size_t k = 0; k < nn.size(); ++k) q[k] = p + pk.delta(p, pk.x[nn[k]]);
        for (int pass = 0; pass < 2; ++pass) {
            int n = 0;
            if (pass == 0 && nn.size() >= 3)
                n = trilaterate(q[0], q[1], q[2], rad + pk.r[nn[0]], rad + pk.r[nn[1]],
                                rad + pk.r[nn[2]], sol);
            if (pass == 1) {
                const double zc = p[2] < 0.5 * reg.lz ? rad : reg.lz - rad;  // nearer wall
                n = bilaterate_in_plane(q[0], q[1], zc, rad + pk.r[nn[0]], rad + pk.r[nn[1]], sol);
            }
            for (int s = 0; s < n; ++s) {
                if (!pk.fits(sol[s], rad)) continue;
                Vec3 c = sol[s];
                c[0] -= reg.lx * std::floor(c[0] / reg.lx);
                pk.add(c, rad);
                ++in_bin[bin_of(rad)];
                return true;
            }
        }
        return false;
    };
    for (int fails = 0; fails < opt.max_failures;) {
        const Vec3 p = random_point(reg.rmin);
        const std::vector<int> nn = pk.nearest(p, 3);
        std::array<int, bins> order;
        for (int b = 0; b < bins; ++b) order[b] = b;
        std::stable_sort(order.begin(), order.end(),
                         [&](int a, int b) { return in_bin[a] < in_bin[b]; });
        size_t total = 0;
        for (size_t c : in_bin) total += c;
        const double cap = 1.5 * static_cast<double>(total) / bins + 5;  // keeps it quasi-uniform
        bool placed = false;
        for (int attempt = 0; attempt < bins && !placed && nn.size() >= 2; ++attempt) {
            const int b = order[attempt];
            if (static_cast<double>(in_bin[b]) > cap) break;
            const double rad =
                reg.rmin + (reg.rmax - reg.rmin) * (b + unit(rng)) / static_cast<double>(bins);
            placed = try_place(p, nn, rad);
        }
        if (placed)
            fails = 0;
        else
            ++fails;
    }

    SphereSet out;
    for (size_t k = first_new; k < pk.r.size(); ++k) {
        out.x.push_back(pk.x[k]);
        out.r.push_back(pk.r[k]);
    }
    return out;
}

}  // namespace gouge
