#include "domain/slab_partition.hpp"

#include "core/errors.hpp"
#include "domain/ghost_exchange.hpp"
#include "domain/ordered_gather.hpp"
#include "domain/traffic.hpp"

#include <algorithm>
#include <cstring>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace gouge::domain {

namespace {

constexpr int tag_migrants = 72, tag_histories = 73, tag_borders = 74;
constexpr int state_values = 15;  // x, v, w, f, torque

// A particle on its way to another rank: its global index and its dynamic state (the static
// columns every rank holds).
struct Carried {
    std::int64_t global = 0;
    double state[state_values] = {};
    double x() const { return state[0]; }
};

// A pair's contact history between two global indices.
struct PairRecord {
    std::int64_t i = 0, j = 0;
    double spring[3] = {};
    std::uint8_t sliding = 0;
};

static_assert(std::is_trivially_copyable_v<Carried> && std::is_trivially_copyable_v<PairRecord>);

Carried carry(const Particles& p, Index l, std::int64_t global) {
    Carried c;
    c.global = global;
    const Mat3X* columns[5] = {&p.x, &p.v, &p.w, &p.f, &p.torque};
    for (int a = 0; a < 5; ++a)
        for (int d = 0; d < 3; ++d) c.state[3 * a + d] = (*columns[a])(d, l);
    return c;
}

void place_state(const Carried& c, Particles& p, Index l) {
    Mat3X* columns[5] = {&p.x, &p.v, &p.w, &p.f, &p.torque};
    for (int a = 0; a < 5; ++a)
        for (int d = 0; d < 3; ++d) (*columns[a])(d, l) = c.state[3 * a + d];
}

// Sends out[k] to ranks[k] and returns what ranks[k] sent back (collective over the neighbours).
template <typename T>
std::vector<std::vector<T>> swap(MPI_Comm comm, const std::vector<Neighbour>& neighbours,
                                 const std::vector<std::vector<T>>& out, int tag) {
    const size_t n = neighbours.size();
    std::vector<MPI_Request> sends(n);
    for (size_t k = 0; k < n; ++k) {
        MPI_Isend(out[k].data(), static_cast<int>(out[k].size() * sizeof(T)), MPI_BYTE,
                  neighbours[k].rank, tag, comm, &sends[k]);
        count_sent(static_cast<std::int64_t>(out[k].size() * sizeof(T)), 1);
    }
    std::vector<std::vector<T>> in(n);
    for (size_t k = 0; k < n; ++k) {
        MPI_Status status;
        MPI_Probe(neighbours[k].rank, tag, comm, &status);
        int bytes = 0;
        MPI_Get_count(&status, MPI_BYTE, &bytes);
        in[k].resize(static_cast<size_t>(bytes) / sizeof(T));
        MPI_Recv(in[k].data(), bytes, MPI_BYTE, neighbours[k].rank, tag, comm, MPI_STATUS_IGNORE);
    }
    MPI_Waitall(static_cast<int>(n), sends.data(), MPI_STATUSES_IGNORE);
    return in;
}

int slot_of(const std::vector<Neighbour>& neighbours, int rank) {
    for (size_t k = 0; k < neighbours.size(); ++k)
        if (neighbours[k].rank == rank) return static_cast<int>(k);
    return -1;
}

bool by_global(const Carried& a, const Carried& b) {
    return a.global < b.global;
}

// The new layout of the rank: owned particles and ghosts interleaved in ascending global index,
// with the neighbours' lists in the orders they were sent. Returns local_of (global -> local).
std::vector<Index> lay_out(Subdomain& sub, const std::vector<Carried>& owned,
                           const std::vector<std::vector<Carried>>& ghosts,
                           const std::vector<std::vector<Carried>>& border,
                           std::vector<const Carried*>& order) {
    order.clear();
    std::vector<std::uint8_t> is_ghost;
    for (const Carried& c : owned) order.push_back(&c);
    for (const auto& list : ghosts)
        for (const Carried& c : list) order.push_back(&c);
    std::sort(order.begin(), order.end(),
              [](const Carried* a, const Carried* b) { return a->global < b->global; });
    std::vector<Index> local_of(static_cast<size_t>(sub.whole_count), -1);
    sub.global.assign(order.size(), 0);
    sub.ghost.assign(order.size(), 1);
    for (size_t l = 0; l < order.size(); ++l) {
        sub.global[l] = static_cast<Index>(order[l]->global);
        local_of[static_cast<size_t>(order[l]->global)] = static_cast<Index>(l);
    }
    for (const Carried& c : owned) sub.ghost[static_cast<size_t>(local_of[c.global])] = 0;
    for (size_t k = 0; k < sub.neighbours.size(); ++k) {
        Neighbour& nb = sub.neighbours[k];
        nb.send.clear();
        nb.receive.clear();
        for (const Carried& c : border[k]) nb.send.push_back(local_of[c.global]);
        for (const Carried& c : ghosts[k]) nb.receive.push_back(local_of[c.global]);
    }
    return local_of;
}

Particles new_particles(const Particles& whole, const std::vector<const Carried*>& order) {
    Particles p;
    p.resize(static_cast<Index>(order.size()));
    for (size_t l = 0; l < order.size(); ++l) {
        const Index g = static_cast<Index>(order[l]->global);
        const Index i = static_cast<Index>(l);
        p.radius[i] = whole.radius[g];
        p.mass[i] = whole.mass[g];
        p.inv_mass[i] = whole.inv_mass[g];
        p.inv_inertia[i] = whole.inv_inertia[g];
        p.id[l] = whole.id[static_cast<size_t>(g)];
        p.group[l] = whole.group[static_cast<size_t>(g)];
        place_state(*order[l], p, i);
    }
    return p;
}

// The histories the rank knows (its old pairs', and those that came with its new particles)
// between two particles it now holds, as a list in the new local indices.
PairList new_history(const std::vector<std::vector<PairRecord>>& known,
                     const std::vector<std::vector<PairRecord>>& arrived,
                     const std::vector<Index>& local_of, Index n, std::int64_t builds) {
    struct Local {
        Index i, j;
        const PairRecord* r;
    };
    std::vector<Local> pairs;
    for (const auto* lists : {&known, &arrived})
        for (const auto& list : *lists)
            for (const PairRecord& r : list) {
                const Index i = local_of[static_cast<size_t>(r.i)];
                const Index j = local_of[static_cast<size_t>(r.j)];
                if (i >= 0 && j >= 0) pairs.push_back({i, j, &r});
            }
    std::stable_sort(pairs.begin(), pairs.end(), [](const Local& a, const Local& b) {
        return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
    PairList out;
    out.builds = builds;
    out.start.assign(static_cast<size_t>(n) + 1, 0);
    for (size_t k = 0; k < pairs.size(); ++k) {
        if (k > 0 && pairs[k].i == pairs[k - 1].i && pairs[k].j == pairs[k - 1].j) continue;
        ShearHistory h;
        for (int d = 0; d < 3; ++d) h.spring[d] = pairs[k].r->spring[d];
        h.sliding = pairs[k].r->sliding != 0;
        out.partner.push_back(pairs[k].j);
        out.history.push_back(h);
        ++out.start[static_cast<size_t>(pairs[k].i) + 1];
    }
    for (size_t l = 0; l < static_cast<size_t>(n); ++l) out.start[l + 1] += out.start[l];
    return out;
}

}  // namespace

SlabPartition::SlabPartition(MPI_Comm comm, const Simulation& whole, const Slabs& slabs,
                             Simulation& local)
    : comm_(comm), whole_(whole.p), bonds_(whole.bonds), sets_(whole.sets) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    local = split(whole, slabs, rank, sub_);
}

StepVerdict SlabPartition::agree(const StepVerdict& mine) {
    const PurposeScope purpose(Purpose::agreement);
    int in[3] = {mine.failed, mine.rebuild, mine.stop}, out[3] = {0, 0, 0};
    MPI_Allreduce(in, out, 3, MPI_INT, MPI_MAX, comm_);
    count_to_every_rank(sub_.slabs.ranks, sizeof in);
    return StepVerdict{out[0] != 0, out[1] != 0, out[2] != 0};
}

void SlabPartition::exchange(Simulation& sim) {
    const PurposeScope purpose(Purpose::ghosts);
    exchange_ghosts(comm_, sub_, sim.p);
}

void SlabPartition::fail_together(const std::string& problem) {
    StepVerdict mine;
    mine.failed = !problem.empty();
    if (!agree(mine).failed) return;
    throw NumericalError(problem.empty() ? "rank " + std::to_string(sub_.rank) +
                                               ": another rank of this run failed (its rank "
                                               "names the cause)"
                                         : problem);
}

double SlabPartition::smallest_radius() const {
    return whole_.size() > 0 ? whole_.radius.minCoeff() : 1.0;
}

Vec3 SlabPartition::member_sum(const Simulation& sim, int s,
                               const std::function<Vec3(size_t k, Index l)>& term) {
    const PurposeScope purpose(Purpose::set_sums);
    const BoundarySet& set = sim.sets[static_cast<size_t>(s)];
    std::vector<std::int64_t> keys;
    std::vector<Vec3> terms;
    for (size_t k = 0; k < set.members.size(); ++k) {
        const Index l = set.members[k];
        if (!sub_.owns(l)) continue;
        keys.push_back(sub_.global[static_cast<size_t>(l)]);
        terms.push_back(term(k, l));
    }
    return sum_in_order(comm_, keys, terms);
}

Vec3 SlabPartition::set_force(const Simulation& sim, int s) {
    const BoundarySet& set = sim.sets[static_cast<size_t>(s)];
    return member_sum(sim, s, [&](size_t k, Index l) {
        return set.tethered() ? set.tether_pull(k, sim.p) : Vec3(sim.p.f.col(l));
    });
}

Vec3 SlabPartition::member_displacement(const Simulation& sim, int s, Index& members) {
    const BoundarySet& set = sim.sets[static_cast<size_t>(s)];
    members = static_cast<Index>(sets_[static_cast<size_t>(s)].members.size());
    return member_sum(sim, s, [&](size_t k, Index l) {
        return Vec3(sim.p.x.col(l) - set.x0.col(static_cast<Index>(k)));
    });
}

void SlabPartition::gather_state(const Simulation& sim, Particles& whole,
                                 std::vector<BoundarySet>& sets) {
    whole = whole_;
    std::vector<std::int64_t> keys;
    std::vector<double> values;
    for (Index l = 0; l < sub_.local_count(); ++l) {
        if (!sub_.owns(l)) continue;
        const Carried c = carry(sim.p, l, sub_.global[static_cast<size_t>(l)]);
        keys.push_back(c.global);
        values.insert(values.end(), c.state, c.state + state_values);
    }
    const std::vector<double> all = gather_in_order(comm_, keys, values, state_values);
    if (all.size() != static_cast<size_t>(whole.size()) * state_values)
        throw std::logic_error("gather_state: the ranks own " +
                               std::to_string(all.size() / state_values) + " particles of " +
                               std::to_string(whole.size()));
    for (Index g = 0; g < whole.size(); ++g) {
        Carried c;
        std::copy_n(all.begin() + static_cast<std::ptrdiff_t>(g) * state_values, state_values,
                    c.state);
        place_state(c, whole, g);
    }
    sets = sets_;
    copy_motion_state(sim.sets, sets);  // the same on every rank
}

namespace {

// The contact history of every rank's pairs whose owner it owns (each pair once), in the whole
// run's order, as the whole run's list holds it (the pairs without history left out, as a run
// file leaves them out).
PairList whole_history(MPI_Comm comm, const Subdomain& sub, const PairList& local) {
    std::vector<std::int64_t> keys;
    std::vector<double> values;
    const auto n = static_cast<std::int64_t>(sub.whole_count);
    for (Index k = 0; k < local.pair_count(); ++k) {
        const Index i = local.owner[static_cast<size_t>(k)];
        if (!sub.owns(i)) continue;
        const ShearHistory& h = local.history[static_cast<size_t>(k)];
        if (h.spring.isZero(0.0) && !h.sliding) continue;
        const Index j = local.partner[static_cast<size_t>(k)];
        keys.push_back(sub.global[static_cast<size_t>(i)] * n + sub.global[static_cast<size_t>(j)]);
        values.insert(values.end(), {h.spring[0], h.spring[1], h.spring[2], h.sliding ? 1.0 : 0.0});
    }
    std::vector<std::int64_t> all_keys;
    const std::vector<double> all = gather_in_order(comm, keys, values, 4, &all_keys);
    PairList out;
    out.start.assign(static_cast<size_t>(n) + 1, 0);
    for (size_t k = 0; k < all_keys.size(); ++k) {
        out.partner.push_back(static_cast<Index>(all_keys[k] % n));
        out.history.push_back(
            ShearHistory{Vec3(all[4 * k], all[4 * k + 1], all[4 * k + 2]), all[4 * k + 3] != 0.0});
        ++out.start[static_cast<size_t>(all_keys[k] / n) + 1];
    }
    for (size_t i = 0; i < static_cast<size_t>(n); ++i) out.start[i + 1] += out.start[i];
    out.x_at_build = gather_owned(comm, sub, local.x_at_build);
    out.skin = local.skin;
    out.builds = local.builds;
    return out;
}

}  // namespace

Simulation SlabPartition::whole(const Simulation& sim) {
    const PurposeScope purpose(Purpose::checkpoints);
    Simulation w;
    gather_state(sim, w.p, w.sets);
    w.pairs = whole_history(comm_, sub_, sim.pairs);
    w.bonds = bonds_;
    copy_run_control(sim, w);
    return w;
}

std::vector<double> SlabPartition::sample(const Simulation& sim) {
    const PurposeScope purpose(Purpose::samples);
    std::vector<BoundarySet> sets;
    gather_state(sim, whole_, sets);
    ContactCounts counts = count_contacts(sim.pairs, sim.ws, sim.ghosts), all;
    MPI_Allreduce(counts.touching.data(), all.touching.data(),
                  static_cast<int>(counts.touching.size()), MPI_INT64_T, MPI_SUM, comm_);
    MPI_Allreduce(counts.slipping.data(), all.slipping.data(),
                  static_cast<int>(counts.slipping.size()), MPI_INT64_T, MPI_SUM, comm_);
    count_to_every_rank(sub_.slabs.ranks,
                        static_cast<std::int64_t>(sizeof(std::int64_t) * (counts.touching.size() +
                                                                          counts.slipping.size())));
    return sample_observables(sim.time(), sim.step, whole_, all, sets, sim.observe);
}

namespace {

// Which owned particles leave for a neighbour (goes: -2 ghost, -1 stays, k: to neighbours[k]),
// with their state; the ones that stay in `owned`. A particle past the neighbours is a problem.
std::string sort_out_leavers(const Simulation& sim, const Subdomain& sub, std::vector<int>& goes,
                             std::vector<std::vector<Carried>>& leaving,
                             std::vector<Carried>& owned) {
    std::string problem;
    goes.assign(static_cast<size_t>(sub.local_count()), -2);
    leaving.assign(sub.neighbours.size(), {});
    for (Index l = 0; l < sub.local_count(); ++l) {
        if (!sub.owns(l)) continue;
        const Carried c = carry(sim.p, l, sub.global[static_cast<size_t>(l)]);
        const int to = sub.slabs.owner(c.x());
        const int k = to == sub.rank ? -1 : slot_of(sub.neighbours, to);
        if (to != sub.rank && k < 0) {
            if (problem.empty()) {
                std::ostringstream msg;
                msg << "particle id " << sim.p.id[static_cast<size_t>(l)]
                    << " crossed more than one slab (" << sub.slabs.width
                    << " L0) between two pair-list builds: the layer has blown up";
                problem = msg.str();
            }
            continue;
        }
        goes[static_cast<size_t>(l)] = k;
        (k < 0 ? owned : leaving[static_cast<size_t>(k)]).push_back(c);
    }
    return problem;
}

// Every pair's history, keyed by global indices, in `known`; the pairs of a leaving particle also
// in the list of the neighbour it leaves for.
void sort_out_histories(const PairList& pairs, const Subdomain& sub, const std::vector<int>& goes,
                        std::vector<PairRecord>& known,
                        std::vector<std::vector<PairRecord>>& leaving) {
    known.clear();
    leaving.assign(sub.neighbours.size(), {});
    for (Index k = 0; k < pairs.pair_count(); ++k) {
        const Index i = pairs.owner[static_cast<size_t>(k)];
        const Index j = pairs.partner[static_cast<size_t>(k)];
        PairRecord r;
        r.i = sub.global[static_cast<size_t>(i)];
        r.j = sub.global[static_cast<size_t>(j)];
        const ShearHistory& h = pairs.history[static_cast<size_t>(k)];
        for (int d = 0; d < 3; ++d) r.spring[d] = h.spring[d];
        r.sliding = h.sliding ? 1 : 0;
        known.push_back(r);
        const int gi = goes[static_cast<size_t>(i)], gj = goes[static_cast<size_t>(j)];
        if (gi >= 0) leaving[static_cast<size_t>(gi)].push_back(r);
        if (gj >= 0 && gj != gi) leaving[static_cast<size_t>(gj)].push_back(r);
    }
}

}  // namespace

void SlabPartition::rebuild(Simulation& sim) {
    const PurposeScope purpose(Purpose::rebuild);
    const std::vector<Neighbour>& nbs = sub_.neighbours;
    // Exchange: the owned particles that left the slab go to the rank that owns them now, with
    // the history of every pair they are in.
    std::vector<int> goes;
    std::vector<std::vector<Carried>> leaving;
    std::vector<Carried> owned;
    fail_together(sort_out_leavers(sim, sub_, goes, leaving, owned));
    for (const auto& list : leaving) migrations_ += static_cast<std::int64_t>(list.size());
    std::vector<std::vector<PairRecord>> histories, known(1);
    sort_out_histories(sim.pairs, sub_, goes, known[0], histories);
    const auto arrived = swap(comm_, nbs, leaving, tag_migrants);
    const auto arrived_history = swap(comm_, nbs, histories, tag_histories);
    for (const auto& list : arrived) owned.insert(owned.end(), list.begin(), list.end());
    std::sort(owned.begin(), owned.end(), by_global);

    // Borders: each rank sends its neighbours the particles it owns within their halo.
    std::vector<std::vector<Carried>> border(nbs.size());
    for (const Carried& c : owned)
        for (int g : sub_.slabs.ghost_ranks(c.x()))
            if (g >= 0) border[static_cast<size_t>(slot_of(nbs, g))].push_back(c);
    const auto ghosts = swap(comm_, nbs, border, tag_borders);

    // The new local arrays, bonds, sets and pair list (with the known histories).
    std::vector<const Carried*> order;
    const std::vector<Index> local_of = lay_out(sub_, owned, ghosts, border, order);
    std::vector<BoundarySet> sets = local_sets(sets_, local_of);
    copy_motion_state(sim.sets, sets);  // the same on every rank
    sim.pairs = new_history(known, arrived_history, local_of, sub_.local_count(), sim.pairs.builds);
    sim.p = new_particles(whole_, order);
    std::string problem;
    try {
        sim.bonds = local_bonds(bonds_, local_of, sub_, sim.p);
    } catch (const NumericalError& e) {
        problem = e.what();
    }
    fail_together(problem);
    sim.sets = std::move(sets);
    sim.ghosts = sub_.ghost;
    sim.ws = ForceWorkspace{};
    sim.ff.tethers.clear();
    sim.build_lists();
}

Simulation spread(MPI_Comm comm, const Simulation& whole) {
    if (whole.integrator != Integrator::symplectic_euler)
        throw ConfigError("a run spread over ranks integrates with symplectic_euler only, not " +
                          integrator_name(whole.integrator));
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    double x_min = 0.0, x_max = 0.0;
    if (whole.p.size() > 0) {
        x_min = whole.p.x.row(0).minCoeff();
        x_max = whole.p.x.row(0).maxCoeff();
    }
    const Slabs slabs = make_slabs(whole.box, x_min, x_max, ranks, halo_of(whole));
    Simulation local;
    local.partition = std::make_shared<SlabPartition>(comm, whole, slabs, local);
    return local;
}

}  // namespace gouge::domain
