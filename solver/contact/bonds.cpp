#include "contact/bonds.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gouge {

void Bonds::add(Index a, Index b, double length, double shift) {
    if (a > b) {
        std::swap(a, b);
        shift = -shift;
    }
    i.push_back(a);
    j.push_back(b);
    r0.push_back(length);
    shift_x.push_back(shift);
}

void Bonds::index(Index particle_count) {
    by_particle_start.assign(particle_count + 1, 0);
    for (Index b = 0; b < size(); ++b) {
        ++by_particle_start[i[b] + 1];
        ++by_particle_start[j[b] + 1];
    }
    std::partial_sum(by_particle_start.begin(), by_particle_start.end(), by_particle_start.begin());
    by_particle.resize(2 * static_cast<size_t>(size()));
    std::vector<Index> fill(by_particle_start.begin(), by_particle_start.end() - 1);
    for (Index b = 0; b < size(); ++b) {
        by_particle[fill[i[b]]++] = b;
        by_particle[fill[j[b]]++] = b;
    }
}

void Bonds::drop_within(const std::vector<std::int32_t>& body, Index particle_count) {
    if (body.empty()) return;
    Index kept = 0;
    for (Index b = 0; b < size(); ++b) {
        const std::int32_t bi = body[static_cast<size_t>(i[b])];
        if (bi != 0 && bi == body[static_cast<size_t>(j[b])]) continue;
        i[kept] = i[b];
        j[kept] = j[b];
        r0[kept] = r0[b];
        shift_x[kept] = shift_x[b];
        ++kept;
    }
    i.resize(kept);
    j.resize(kept);
    r0.resize(kept);
    shift_x.resize(kept);
    index(particle_count);
}

PairExclusions Bonds::exclusions(Index particle_count) const {
    PairExclusions ex;
    ex.start.assign(particle_count + 1, 0);
    for (Index b = 0; b < size(); ++b) ++ex.start[i[b] + 1];
    std::partial_sum(ex.start.begin(), ex.start.end(), ex.start.begin());
    ex.partner.resize(size());
    std::vector<Index> fill(ex.start.begin(), ex.start.end() - 1);
    for (Index b = 0; b < size(); ++b) ex.partner[fill[i[b]]++] = j[b];
    for (Index a = 0; a < particle_count; ++a)
        std::sort(ex.partner.begin() + ex.start[a], ex.partner.begin() + ex.start[a + 1]);
    return ex;
}

Bonds make_bonds(const Particles& p, const Box& box, double tolerance, double kr) {
    Bonds bonds;
    bonds.law.kr = kr;
    const Index n = p.size();
    // Candidate pairs from a pair list with a skin wide enough for the tolerance.
    const double rmax = n > 0 ? p.radius.maxCoeff() : 0.0;
    PairList list;
    build_pair_list(p, p.x, box, 2.0 * rmax * tolerance + 1e-12, PairExclusions{}, PairList{},
                    list);
    for (Index a = 0; a < n; ++a) {
        const Group ga = p.group[a];
        if (ga.kind == Kind::gouge) continue;
        for (Index k = list.owner_begin(a); k < list.owner_end(a); ++k) {
            const Index b = list.partner[k];
            const Group gb = p.group[b];
            if (gb.kind == Kind::gouge || gb.block != ga.block) continue;
            Vec3 d = p.x.col(b) - p.x.col(a);
            d[0] += list.shift_x[k];
            const double sum = p.radius[a] + p.radius[b];
            if (d.norm() - sum < tolerance * sum) bonds.add(a, b, sum, list.shift_x[k]);
        }
    }
    bonds.index(n);
    return bonds;
}

}  // namespace gouge
