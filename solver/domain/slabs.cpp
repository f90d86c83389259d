#include "domain/slabs.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gouge::domain {

double Slabs::folded(double x) const {
    if (!periodic) return x;
    return x - length * std::floor(x / length);
}

int Slabs::owner(double x) const {
    const double u = folded(x) - lo;
    const double s = std::floor(u / width);
    return static_cast<int>(std::clamp(s, 0.0, static_cast<double>(ranks - 1)));
}

int Slabs::before(int rank) const {
    if (ranks == 1) return -1;
    if (rank > 0) return rank - 1;
    return periodic ? ranks - 1 : -1;
}

int Slabs::after(int rank) const {
    if (ranks == 1) return -1;
    if (rank < ranks - 1) return rank + 1;
    return periodic ? 0 : -1;
}

std::array<int, 2> Slabs::ghost_ranks(double x) const {
    std::array<int, 2> out{-1, -1};
    const int s = owner(x);
    const double u = folded(x) - lo;
    // Distances to the slab's faces; a particle clamped into an end slab of a box that is not
    // periodic lies beyond its outer face, which has no rank behind it.
    const double below = u - s * width;
    const double above = (s + 1) * width - u;
    if (before(s) >= 0 && below < halo) out[0] = before(s);
    if (after(s) >= 0 && above < halo) out[1] = after(s);
    if (out[0] >= 0 && out[0] == out[1]) out[1] = -1;
    return out;
}

Slabs make_slabs(const Box& box, double x_min, double x_max, int ranks, double halo) {
    Slabs s;
    s.ranks = ranks;
    s.periodic = box.periodic_x;
    s.lo = box.periodic_x ? 0.0 : x_min;
    s.length = box.periodic_x ? box.lx : x_max - x_min;
    s.halo = halo;
    std::ostringstream why;
    if (ranks < 1) {
        why << "a run needs at least 1 rank, not " << ranks;
        throw ConfigError(why.str());
    }
    if (!(halo > 0.0) || !std::isfinite(halo)) {
        why << "the halo of a split over ranks must be > 0 and finite, not " << halo;
        throw ConfigError(why.str());
    }
    if (ranks > 1 && !(s.length > 0.0)) {
        why << "cannot split a layer of X extent " << s.length << " over " << ranks << " ranks";
        throw ConfigError(why.str());
    }
    s.width = ranks > 1 ? s.length / ranks : std::max(s.length, halo);
    if (ranks > 1 && s.width < halo) {
        const int fit = static_cast<int>(std::floor(s.length / halo));
        why << ranks << " ranks need slabs at least one halo wide (2 r_max + skin = " << halo
            << " L0), but " << s.length << " L0 of X over " << ranks << " slabs gives " << s.width
            << " L0: this layer takes at most " << std::max(fit, 1) << " rank"
            << (fit > 1 ? "s" : "");
        throw ConfigError(why.str());
    }
    return s;
}

std::string describe(const Slabs& s) {
    std::ostringstream out;
    out << s.ranks << " rank" << (s.ranks > 1 ? "s" : "") << ": slabs of " << s.width
        << " L0 along X" << (s.periodic ? " (periodic)" : "") << ", halo " << s.halo << " L0";
    return out.str();
}

}  // namespace gouge::domain
