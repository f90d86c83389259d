#include "contact/force_field.hpp"

#include "contact/pair_batch.hpp"
#include "contact/pair_scatter_avx2.hpp"
#include "core/thread_share.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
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

// Pairs are evaluated in batches: select the touching pairs of a batch, gather their inputs into
// component arrays, evaluate the contact law on all of them in one SIMD loop (branch-free), then
// scatter the results. Each pair's arithmetic is the same whichever batch or lane it lands in,
// and every sum runs in pair order, so results do not depend on the batching. An open pair (about
// a third of the list) costs only its distance test: it exerts nothing, and its history and
// partner share were zeroed when it opened.
// (The batch stages stay out of line so that a profile can tell them apart; one call per 64
// pairs costs nothing.)

// The distance test of pairs [k0, k0 + count): the touching ones go into the batch (their
// owners, partners, separation and radii with them). A pair that was touching at the previous
// evaluation (or may have been: `unknown`) and is open now is marked apart and has its history
// and partner share zeroed after the test loop (rare); any other open pair is apart already.
[[gnu::noinline]] void select_touching(const Particles& p, PairList& pairs, Index k0, int count,
                                       PairBatch& b, ForceWorkspace& ws) {
    const double* __restrict x = p.x.data();
    const double* __restrict radius = p.radius.data();
    const Index* __restrict owner = pairs.owner.data() + k0;
    const Index* __restrict partner = pairs.partner.data() + k0;
    const double* __restrict shift_x = pairs.shift_x.data() + k0;
    const PairState* __restrict state = ws.pair_state.data() + k0;
    int opened[pair_batch_size];  // pairs that were (or may have been) touching and are open
    int n = 0, m = 0;
    for (int q = 0; q < count; ++q) {
        const Index i = owner[q], j = partner[q];
        const double* xi = x + 3 * static_cast<std::ptrdiff_t>(i);
        const double* xj = x + 3 * static_cast<std::ptrdiff_t>(j);
        const double dx = xj[0] - xi[0] + shift_x[q];
        const double dy = xj[1] - xi[1];
        const double dz = xj[2] - xi[2];
        const double ri = radius[i], rj = radius[j];
        const double sum = ri + rj;
        const int touching = dx * dx + dy * dy + dz * dz < sum * sum;  // as in evaluate_batch
        b.k[n] = k0 + q;
        b.i[n] = i;
        b.j[n] = j;
        b.dx[n] = dx;
        b.dy[n] = dy;
        b.dz[n] = dz;
        b.ri[n] = ri;
        b.rj[n] = rj;
        n += touching;
        // Pairs that opened are listed the way touching ones are, by a count, not a jump: a
        // branch on "touching" or on the last state mispredicts on a real packing.
        opened[m] = q;
        m += (touching ^ 1) & static_cast<int>(state[q] != PairState::apart);
    }
    for (int r = 0; r < m; ++r) {  // rare
        const Index k = k0 + opened[r];
        ws.pair_state[k] = PairState::apart;
        pairs.history[k] = ShearHistory{};
        if (!ws.direct) {
            ws.partner_force.col(k).setZero();
            ws.partner_torque.col(k).setZero();
        }
    }
    b.count = n;
}

using Materials = std::array<HookeCundallStrack, kind_count * kind_count>;
using TwoGammas = std::array<double, kind_count * kind_count>;

// Each material's dashpot 2 gamma (0 without one); none at all: no dashpot in the batch.
bool dashpots(const Materials& material, TwoGammas& out) {
    bool any = false;
    for (size_t k = 0; k < material.size(); ++k) {
        out[k] = material[k].restitution < 1.0 ? two_gamma(material[k].restitution) : 0.0;
        any |= out[k] > 0.0;
    }
    return any;
}

// A dashpot's inputs: its 2 gamma and the pair's reduced mass (0 for two prescribed particles,
// which the dashpot then leaves alone).
[[gnu::noinline]] void gather_dashpots(const Particles& p, const TwoGammas& two_gammas,
                                       const PairList& pairs, PairBatch& b) {
    for (int q = 0; q < b.count; ++q) {
        const double inv = p.inv_mass[b.i[q]] + p.inv_mass[b.j[q]];
        b.two_gamma[q] = two_gammas[pairs.material[b.k[q]]];
        b.m_star[q] = inv > 0.0 ? 1.0 / inv : 0.0;
    }
}

[[gnu::noinline]] void gather_batch(const Particles& p, const Materials& material,
                                    const PairList& pairs, PairBatch& b) {
    const double* __restrict v = p.v.data();
    const double* __restrict w = p.w.data();
    const std::uint8_t* __restrict row = pairs.material.data();
    const ShearHistory* __restrict history = pairs.history.data();
    for (int q = 0; q < b.count; ++q) {
        const Index k = b.k[q];
        const std::ptrdiff_t ci = 3 * static_cast<std::ptrdiff_t>(b.i[q]);
        const std::ptrdiff_t cj = 3 * static_cast<std::ptrdiff_t>(b.j[q]);
        b.vx[q] = v[ci] - v[cj];
        b.vy[q] = v[ci + 1] - v[cj + 1];
        b.vz[q] = v[ci + 2] - v[cj + 2];
        b.wix[q] = w[ci];
        b.wiy[q] = w[ci + 1];
        b.wiz[q] = w[ci + 2];
        b.wjx[q] = w[cj];
        b.wjy[q] = w[cj + 1];
        b.wjz[q] = w[cj + 2];
        const HookeCundallStrack& law = material[row[k]];
        b.kn[q] = law.kn;
        b.ks[q] = law.ks;
        b.mu_s[q] = law.mu_static;
        b.mu_d[q] = law.mu_dynamic;
        const ShearHistory& h = history[k];
        b.sx[q] = h.spring[0];
        b.sy[q] = h.spring[1];
        b.sz[q] = h.spring[2];
        b.sliding[q] = static_cast<double>(h.sliding);  // 1.0 or 0.0, without a jump
    }
}

// Histories, states, partner shares and owner sums of the batch's pairs. On one thread
// (`direct`) the partner's sum grows in pair order, as the gather's would; on several the share
// is stored per pair.
template <bool direct>
[[gnu::noinline]] void scatter_batch(Particles& p, PairList& pairs, const PairBatch& b,
                                     ForceWorkspace& ws) {
    double* __restrict f = p.f.data();
    double* __restrict t = p.torque.data();
    ShearHistory* __restrict history = pairs.history.data();
    PairState* __restrict state = ws.pair_state.data();
    double* __restrict share_f = direct ? ws.partner_sum_force.data() : ws.partner_force.data();
    double* __restrict share_t = direct ? ws.partner_sum_torque.data() : ws.partner_torque.data();
    int q = 0;
#if defined(__AVX2__)
    q = b.count / 4 * 4;  // four at a time; the rest below
    avx2::scatter_batch<direct>(f, t, history, reinterpret_cast<std::uint8_t*>(state), share_f,
                                share_t, q, b);
#endif
    for (; q < b.count; ++q) {
        const Index k = b.k[q];
        ShearHistory& h = history[k];
        h.spring = Vec3(b.sx[q], b.sy[q], b.sz[q]);
        h.sliding = b.sliding[q] != 0.0;
        state[k] = static_cast<PairState>(static_cast<std::uint8_t>(b.state[q]));
        const std::ptrdiff_t cs = 3 * static_cast<std::ptrdiff_t>(direct ? b.j[q] : k);
        double* __restrict sf = share_f + cs;
        double* __restrict st = share_t + cs;
        if constexpr (direct) {
            sf[0] += -b.fx[q];
            sf[1] += -b.fy[q];
            sf[2] += -b.fz[q];
            st[0] += b.tjx[q];
            st[1] += b.tjy[q];
            st[2] += b.tjz[q];
        } else {
            sf[0] = -b.fx[q];
            sf[1] = -b.fy[q];
            sf[2] = -b.fz[q];
            st[0] = b.tjx[q];
            st[1] = b.tjy[q];
            st[2] = b.tjz[q];
        }
        const std::ptrdiff_t ci = 3 * static_cast<std::ptrdiff_t>(b.i[q]);
        double* __restrict fi = f + ci;
        double* __restrict ti = t + ci;
        fi[0] += b.fx[q];
        fi[1] += b.fy[q];
        fi[2] += b.fz[q];
        ti[0] += b.tix[q];
        ti[1] += b.tiy[q];
        ti[2] += b.tiz[q];
    }
}

void pair_forces(Particles& p, const Materials& material, bool radius_scaling, PairList& pairs,
                 double dt, ForceWorkspace& ws) {
    const auto [lo, hi] = owner_range(pairs, p.size());
    for (Index i = lo; i < hi; ++i) {
        p.f.col(i).setZero();
        p.torque.col(i).setZero();
    }
    TwoGammas two_gammas;
    const bool dashpot = dashpots(material, two_gammas);
    // One batch per thread for the whole run: zeroed once (then its padding lanes hold values of
    // earlier batches, which are never read back), not at every evaluation.
    static thread_local PairBatch b{};
    const Index end = pairs.owner_begin(hi);
    for (Index k0 = pairs.owner_begin(lo); k0 < end; k0 += pair_batch_size) {
        const int count = static_cast<int>(std::min<Index>(pair_batch_size, end - k0));
        select_touching(p, pairs, k0, count, b, ws);
        gather_batch(p, material, pairs, b);
        if (dashpot) gather_dashpots(p, two_gammas, pairs, b);
        if (radius_scaling)
            dashpot ? evaluate_batch<true, true>(dt, b) : evaluate_batch<true>(dt, b);
        else
            dashpot ? evaluate_batch<false, true>(dt, b) : evaluate_batch<false>(dt, b);
        ws.direct ? scatter_batch<true>(p, pairs, b, ws) : scatter_batch<false>(p, pairs, b, ws);
    }
}

}  // namespace

void size_workspace(const PairList& pairs, const Bonds& bonds, Index n, ForceWorkspace& ws) {
    const Index np = pairs.pair_count();
    const bool direct = omp_get_max_threads() == 1;
    // After a rebuild, or when the per-pair partner shares were not kept (one thread), no stored
    // state can be trusted: `unknown` makes the next evaluation zero every open pair.
    const bool stale = ws.sized_for != pairs.builds ||
                       static_cast<Index>(ws.pair_state.size()) != np || (ws.direct && !direct);
    if (!direct && ws.partner_force.cols() != np) {
        ws.partner_force.resize(3, np);
        ws.partner_torque.resize(3, np);
    }
    if (direct && ws.partner_sum_force.cols() != n) {  // zero; gather_particles leaves them so
        ws.partner_sum_force.setZero(3, n);
        ws.partner_sum_torque.setZero(3, n);
    }
    if (stale) ws.pair_state.assign(np, PairState::unknown);
    ws.sized_for = pairs.builds;
    ws.direct = direct;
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

void gather_particles(Index lo, Index hi, Particles& p, const ForceField& ff, const Bonds& bonds,
                      const PairList& pairs, ForceWorkspace& ws) {
    // Stage by stage over the range, each stage a loop the compiler can vectorise; every
    // particle still sees the canonical order of additions: partner shares + own sum, bonds,
    // the walls in their order, the tether, damping.
    double* __restrict f = p.f.data();
    double* __restrict t = p.torque.data();
    if (ws.direct) {  // the partner sums are read and zeroed for the next evaluation
        double* __restrict psf = ws.partner_sum_force.data();
        double* __restrict pst = ws.partner_sum_torque.data();
#pragma omp simd
        for (Index c = 3 * lo; c < 3 * hi; ++c) {
            f[c] = psf[c] + f[c];
            t[c] = pst[c] + t[c];
            psf[c] = 0.0;
            pst[c] = 0.0;
        }
    } else {
        for (Index i = lo; i < hi; ++i) {
            Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
            for (Index r = pairs.reverse_start[i]; r < pairs.reverse_start[i + 1]; ++r) {
                const Index k = pairs.reverse_pair[r];
                fi += ws.partner_force.col(k);
                ti += ws.partner_torque.col(k);
            }
            p.f.col(i) = fi + p.f.col(i);
            p.torque.col(i) = ti + p.torque.col(i);
        }
    }
    if (!bonds.by_particle_start.empty()) {
        for (Index i = lo; i < hi; ++i) {
            double fx = f[3 * i], fy = f[3 * i + 1], fz = f[3 * i + 2];
            for (Index r = bonds.by_particle_start[i]; r < bonds.by_particle_start[i + 1]; ++r) {
                // The force on end i, or minus it on end j (f + (-b) is exactly f - b): a
                // select, not a branch that mispredicts.
                const Index b = bonds.by_particle[r];
                const double sign = bonds.i[b] == i ? 1.0 : -1.0;
                const double* bf = ws.bond_force.col(b).data();
                fx += sign * bf[0];
                fy += sign * bf[1];
                fz += sign * bf[2];
            }
            f[3 * i] = fx;
            f[3 * i + 1] = fy;
            f[3 * i + 2] = fz;
        }
    }
    const double* __restrict x = p.x.data();
    const double* __restrict radius = p.radius.data();
    const bool radius_scaling = ff.scaling == StiffnessScaling::radius;
    for (const ElasticWall& w : ff.walls) {
        const int a = w.axis;
#pragma omp simd
        for (Index i = lo; i < hi; ++i) {
            const double wall_scale = radius_scaling ? std::numbers::pi * radius[i] : 1.0;
            f[3 * i + a] += evaluate(w, x[3 * i + a], radius[i], wall_scale);
        }
    }
    for (const Tether& th : ff.tethers) {
        const Index i = th.particle;
        if (i < lo || i >= hi) continue;
        for (int c = 0; c < 3; ++c) f[3 * i + c] += tether_force(th.k, th.anchor[c], x[3 * i + c]);
    }
    // Damping: viscous drag, then local damping, on free particles (spin on rotating ones).
    const double* __restrict v = p.v.data();
    const double* __restrict om = p.w.data();
    const double* __restrict inv_mass = p.inv_mass.data();
    const double* __restrict inv_inertia = p.inv_inertia.data();
    if (ff.damping > 0.0) {
        const double* __restrict mass = p.mass.data();
        const double nu = ff.damping;
#pragma omp simd
        for (Index i = lo; i < hi; ++i) {
            const bool moves = inv_mass[i] > 0.0, spins = moves && inv_inertia[i] > 0.0;
            const double drag = nu * mass[i];
            const double spin_drag = nu * (0.4 * mass[i] * radius[i] * radius[i]);  // I
            for (int c = 0; c < 3; ++c) {
                f[3 * i + c] = moves ? f[3 * i + c] - drag * v[3 * i + c] : f[3 * i + c];
                t[3 * i + c] = spins ? t[3 * i + c] - spin_drag * om[3 * i + c] : t[3 * i + c];
            }
        }
    }
    if (ff.local_damping > 0.0) {
        const double alpha = ff.local_damping;
#pragma omp simd
        for (Index i = lo; i < hi; ++i) {
            const bool moves = inv_mass[i] > 0.0, spins = moves && inv_inertia[i] > 0.0;
            for (int c = 0; c < 3; ++c) {
                const double vc = v[3 * i + c], wc = om[3 * i + c];
                const double sv = static_cast<double>((vc > 0.0) - (vc < 0.0));
                const double sw = static_cast<double>((wc > 0.0) - (wc < 0.0));
                const double fc = f[3 * i + c], tc = t[3 * i + c];
                f[3 * i + c] = moves ? fc - alpha * std::abs(fc) * sv : fc;
                t[3 * i + c] = spins ? tc - alpha * std::abs(tc) * sw : tc;
            }
        }
    }
}

void compute_forces(Particles& p, const ForceField& ff, const Bonds& bonds, PairList& pairs,
                    double dt, ForceWorkspace& ws) {
    const Index n = p.size();
    size_workspace(pairs, bonds, n, ws);
#pragma omp parallel
    {
        pair_and_bond_phase(p, ff, bonds, pairs, dt, ws);
#pragma omp barrier
        const auto [lo, hi] = static_share(n);
        gather_particles(lo, hi, p, ff, bonds, pairs, ws);
    }
}

}  // namespace gouge
