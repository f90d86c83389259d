#include "neighbor/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace gouge {

namespace {

template <class Array> void permute_columns(Array& a, const std::vector<Index>& order) {
    Array out = a;
    for (size_t k = 0; k < order.size(); ++k) out.col(static_cast<Index>(k)) = a.col(order[k]);
    a = std::move(out);
}

template <class Vector> void permute_entries(Vector& a, const std::vector<Index>& order) {
    Vector out = a;
    for (size_t k = 0; k < order.size(); ++k) out[static_cast<Index>(k)] = a[order[k]];
    a = std::move(out);
}

}  // namespace

std::vector<Index> spatial_order(const Particles& p, const Box& box, double cell) {
    const Index n = p.size();
    std::vector<Index> order(n);
    std::iota(order.begin(), order.end(), Index{0});
    if (n < 2 || !(cell > 0.0)) return order;
    const Eigen::Vector3d lo = p.x.rowwise().minCoeff();
    const Eigen::Vector3d hi = p.x.rowwise().maxCoeff();
    // Cell indices are clamped to [0, 2^20) per axis before they become integers, so that a
    // scene with absurd or non-finite positions (found by fuzzing) cannot overflow the key; any
    // real scene has far fewer cells, and its order is unchanged.
    constexpr double cap = 1 << 20;
    auto cell_of = [&](double offset) -> std::int64_t {
        const double c = offset / cell;
        return static_cast<std::int64_t>(!(c >= 0.0) ? 0.0 : c > cap - 1 ? cap - 1 : c);
    };
    auto cells_along = [&](int a) {
        const double extent = (a == 0 && box.periodic_x) ? box.lx : hi[a] - lo[a];
        return cell_of(extent) + 1;
    };
    const std::int64_t ny = cells_along(1), nz = cells_along(2);
    std::vector<std::int64_t> key(n);
    for (Index i = 0; i < n; ++i) {
        double x = p.x(0, i) - lo[0];
        if (box.periodic_x) x = p.x(0, i) - box.lx * std::floor(p.x(0, i) / box.lx);
        const std::int64_t cx = cell_of(x);
        const std::int64_t cy = std::min(ny - 1, cell_of(p.x(1, i) - lo[1]));
        const std::int64_t cz = std::min(nz - 1, cell_of(p.x(2, i) - lo[2]));
        key[i] = (cx * ny + cy) * nz + cz;
    }
    std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return key[a] < key[b]; });
    return order;
}

void permute(Particles& p, const std::vector<Index>& order) {
    permute_columns(p.x, order);
    permute_columns(p.v, order);
    permute_columns(p.w, order);
    permute_columns(p.f, order);
    permute_columns(p.torque, order);
    permute_entries(p.radius, order);
    permute_entries(p.mass, order);
    permute_entries(p.inv_mass, order);
    permute_entries(p.inv_inertia, order);
    permute_entries(p.id, order);
    permute_entries(p.group, order);
}

void sort_spatially(Particles& p, const Box& box, double cell) {
    permute(p, spatial_order(p, box, cell));
}

}  // namespace gouge
