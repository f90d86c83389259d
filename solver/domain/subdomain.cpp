#include "domain/subdomain.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <sstream>

namespace gouge::domain {

namespace {

// Which particles of the whole run the rank holds, and the neighbours' lists.
void choose_particles(const Mat3X& x, const Slabs& slabs, int rank, Subdomain& out) {
    const Index n = static_cast<Index>(x.cols());
    out.global.clear();
    out.ghost.clear();
    out.neighbours.clear();
    auto neighbour = [&](int r) -> Neighbour& {
        for (Neighbour& nb : out.neighbours)
            if (nb.rank == r) return nb;
        out.neighbours.push_back(Neighbour{r, {}, {}});
        return out.neighbours.back();
    };
    for (int r : {slabs.before(rank), slabs.after(rank)})
        if (r >= 0 && r != rank) neighbour(r);
    for (Index i = 0; i < n; ++i) {
        const int owner = slabs.owner(x(0, i));
        const std::array<int, 2> ghosts = slabs.ghost_ranks(x(0, i));
        const Index local = static_cast<Index>(out.global.size());
        if (owner == rank) {
            out.global.push_back(i);
            out.ghost.push_back(0);
            for (int g : ghosts)
                if (g >= 0) neighbour(g).send.push_back(local);
        } else if (ghosts[0] == rank || ghosts[1] == rank) {
            out.global.push_back(i);
            out.ghost.push_back(1);
            neighbour(owner).receive.push_back(local);
        }
    }
}

Particles take_particles(const Particles& p, const std::vector<Index>& global) {
    Particles out;
    const Index n = static_cast<Index>(global.size());
    out.resize(n);
    for (Index l = 0; l < n; ++l) {
        const Index g = global[static_cast<size_t>(l)];
        out.x.col(l) = p.x.col(g);
        out.v.col(l) = p.v.col(g);
        out.w.col(l) = p.w.col(g);
        out.f.col(l) = p.f.col(g);
        out.torque.col(l) = p.torque.col(g);
        out.radius[l] = p.radius[g];
        out.mass[l] = p.mass[g];
        out.inv_mass[l] = p.inv_mass[g];
        out.inv_inertia[l] = p.inv_inertia[g];
        out.id[static_cast<size_t>(l)] = p.id[static_cast<size_t>(g)];
        out.group[static_cast<size_t>(l)] = p.group[static_cast<size_t>(g)];
    }
    return out;
}

}  // namespace

Bonds local_bonds(const Bonds& whole, const std::vector<Index>& local_of, const Subdomain& sub,
                  const Particles& p) {
    Bonds out;
    out.law = whole.law;
    for (Index b = 0; b < whole.size(); ++b) {
        const Index i = local_of[static_cast<size_t>(whole.i[b])];
        const Index j = local_of[static_cast<size_t>(whole.j[b])];
        const bool mine = (i >= 0 && sub.owns(i)) || (j >= 0 && sub.owns(j));
        if (!mine) continue;
        if (i < 0 || j < 0) {
            const Index held = i >= 0 ? i : j;
            std::ostringstream msg;
            msg << "a bond of particle id " << p.id[static_cast<size_t>(held)]
                << " reaches past the halo of rank " << sub.rank << " (" << sub.slabs.halo
                << " L0): the layer has come apart";
            throw NumericalError(msg.str());
        }
        out.add(i, j, whole.r0[static_cast<size_t>(b)], whole.shift_x[static_cast<size_t>(b)]);
    }
    out.index(sub.local_count());
    return out;
}

std::vector<BoundarySet> local_sets(const std::vector<BoundarySet>& whole,
                                    const std::vector<Index>& local_of) {
    std::vector<BoundarySet> out = whole;
    for (size_t s = 0; s < whole.size(); ++s) {
        BoundarySet& set = out[s];
        set.members.clear();
        std::vector<Index> kept;
        for (size_t k = 0; k < whole[s].members.size(); ++k) {
            const Index l = local_of[static_cast<size_t>(whole[s].members[k])];
            if (l < 0) continue;
            set.members.push_back(l);
            kept.push_back(static_cast<Index>(k));
        }
        set.x0.resize(3, static_cast<Index>(kept.size()));
        for (size_t k = 0; k < kept.size(); ++k)
            set.x0.col(static_cast<Index>(k)) = whole[s].x0.col(kept[k]);
    }
    return out;
}

// The whole list's pairs between two particles the rank holds, in local indices: the history the
// local list is built with.
PairList local_history(const PairList& whole, const std::vector<Index>& global,
                       const std::vector<Index>& local_of) {
    PairList out;
    const Index n = static_cast<Index>(global.size());
    out.builds = whole.builds;
    out.start.assign(static_cast<size_t>(n) + 1, 0);
    for (Index l = 0; l < n; ++l) {
        const Index g = global[static_cast<size_t>(l)];
        for (Index k = whole.owner_begin(g); k < whole.owner_end(g); ++k) {
            const Index lj = local_of[static_cast<size_t>(whole.partner[k])];
            if (lj < 0) continue;
            out.partner.push_back(lj);
            out.history.push_back(whole.history[static_cast<size_t>(k)]);
        }
        out.start[static_cast<size_t>(l) + 1] = static_cast<Index>(out.partner.size());
    }
    return out;
}

void copy_run_control(const Simulation& from, Simulation& to) {
    to.box = from.box;
    to.ff = from.ff;
    to.ff.tethers.clear();
    to.observe = from.observe;
    to.series = from.series;
    to.integrator = from.integrator;
    to.dt = from.dt;
    to.skin = from.skin;
    to.step = from.step;
    to.sample_every = from.sample_every;
    to.dense_windows = from.dense_windows;
    to.forces_current = from.forces_current;
    to.fuse_steps = from.fuse_steps;
}

void copy_motion_state(const std::vector<BoundarySet>& from, std::vector<BoundarySet>& to) {
    for (size_t s = 0; s < to.size(); ++s) {
        for (int a = 0; a < 3; ++a) to[s].axis[a] = from[s].axis[a];
        to[s].anchor_offset = from[s].anchor_offset;
    }
}

double halo_of(const Simulation& whole) {
    const double rmax = whole.p.size() > 0 ? whole.p.radius.maxCoeff() : 0.0;
    return 2.0 * rmax + whole.skin;
}

Simulation split(const Simulation& whole, const Slabs& slabs, int rank, Subdomain& out) {
    const Index n = whole.p.size();
    const bool built = whole.pairs.x_at_build.cols() == n;
    const Mat3X& at_build = built ? whole.pairs.x_at_build : whole.p.x;
    out.slabs = slabs;
    out.rank = rank;
    out.whole_count = n;
    choose_particles(at_build, slabs, rank, out);
    std::vector<Index> local_of(static_cast<size_t>(n), -1);
    for (Index l = 0; l < out.local_count(); ++l)
        local_of[static_cast<size_t>(out.global[static_cast<size_t>(l)])] = l;

    Simulation local;
    local.p = take_particles(whole.p, out.global);
    copy_run_control(whole, local);
    local.bonds = local_bonds(whole.bonds, local_of, out, local.p);
    local.sets = local_sets(whole.sets, local_of);
    local.ghosts = out.ghost;
    local.pairs = local_history(whole.pairs, out.global, local_of);
    Mat3X local_at_build(3, out.local_count());
    for (Index l = 0; l < out.local_count(); ++l)
        local_at_build.col(l) = at_build.col(out.global[static_cast<size_t>(l)]);
    local.build_lists(&local_at_build);
    local.pairs.builds = whole.pairs.builds;  // the same list, built again: the whole run's count
    return local;
}

}  // namespace gouge::domain
