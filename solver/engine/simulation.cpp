#include "engine/simulation.hpp"

#include "core/errors.hpp"
#include "core/stop.hpp"
#include "core/thread_share.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <vector>

namespace gouge {

StabilityEstimate Simulation::stability() const {
    StabilityEstimate est;
    est.critical_dt = std::numeric_limits<double>::infinity();
    est.estimate_dt = std::numeric_limits<double>::infinity();
    const double rmax = p.size() > 0 ? p.radius.maxCoeff() : 0.0;
    std::vector<int> bond_count(static_cast<size_t>(p.size()), 0);
    std::vector<double> tether(static_cast<size_t>(p.size()), 0.0);
    for (const BoundarySet& s : sets)
        for (Index i : s.members) tether[static_cast<size_t>(i)] = s.tether;
    for (Index b = 0; b < bonds.size(); ++b) {
        ++bond_count[static_cast<size_t>(bonds.i[b])];
        ++bond_count[static_cast<size_t>(bonds.j[b])];
    }
    for (Index i = 0; i < p.size(); ++i) {
        if (p.inv_mass[i] == 0.0) continue;  // a prescribed particle cannot go unstable
        const double k = std::max(ff.max_stiffness(p.group[i].kind, p.radius[i], rmax, bonds),
                                  tether[static_cast<size_t>(i)]);
        if (k <= 0.0) continue;
        const double t = std::sqrt(p.mass[i] / k);
        if (t < est.critical_dt) {
            est.critical_dt = t;
            est.particle = p.id[i];
            est.mass = p.mass[i];
            est.stiffness = k;
        }
        const int z = std::max(nominal_coordination, bond_count[static_cast<size_t>(i)]);
        const bool spins = p.inv_inertia[i] > 0.0;
        const double rotation =
            spins ? 1.0 + p.mass[i] * p.radius[i] * p.radius[i] * p.inv_inertia[i] : 1.0;
        const double e = 2.0 / std::sqrt(z * k * rotation / p.mass[i]);
        if (e < est.estimate_dt) {
            est.estimate_dt = e;
            est.estimate_particle = p.id[i];
            est.coordination = z;
            est.rotates = spins;
        }
    }
    return est;
}

const Particles& Simulation::whole_particles() const {
    return partition ? partition->whole_particles() : p;
}

int Simulation::set_index(const std::string& name) const {
    for (size_t s = 0; s < sets.size(); ++s)
        if (sets[s].name == name) return static_cast<int>(s);
    return -1;
}

void Simulation::prepare(const Mat3X* x_at_build) {
    const double t = time();
    for (const BoundarySet& s : sets) place(s, p, t);
    build_lists(x_at_build);
    if (integrator == Integrator::velocity_verlet && !forces_current) {
        // Fresh start: the initial forces, with dt = 0 so that no shear spring advances.
        anchor_tethers();
        compute_forces(p, ff, bonds, pairs, 0.0, ws);
        forces_current = true;
        if (step % sample_every == 0) sample();
    }
}

void Simulation::build_lists(const Mat3X* x_at_build) {
    const std::vector<std::int32_t> body = rigid_bodies(sets, p.size());
    bonds.drop_within(body, p.size());
    exclusions = bonds.exclusions(p.size());
    exclusions.body = body;
    exclusions.ghost = ghosts;
    PairList fresh;
    build_pair_list(p, x_at_build ? *x_at_build : p.x, box, skin, exclusions, pairs, fresh);
    pairs = std::move(fresh);
}

void Simulation::anchor_tethers() {
    ff.tethers.clear();
    for (size_t k = 0; k < sets.size(); ++k) {
        BoundarySet& s = sets[k];
        if (!s.tethered()) continue;
        if (!partition) {
            anchor(s, p, time(), ff.tethers);
            continue;
        }
        Index members = 0;
        const Vec3 moved = partition->member_displacement(*this, static_cast<int>(k), members);
        place_anchors(s, moved, members, time());
        append_tethers(s, ff.tethers);
    }
}

void Simulation::update_all_servos() {
    if (!partition) {
        for (BoundarySet& b : sets) update_servos(b, p, dt);
        return;
    }
    for (size_t k = 0; k < sets.size(); ++k)
        if (sets[k].has_servo() && !sets[k].tethered())
            update_servos(sets[k], partition->set_force(*this, static_cast<int>(k)), dt);
}

bool Simulation::dense(double t) const {
    for (const auto& [a, b] : dense_windows)
        if (t >= a && t <= b) return true;
    return false;
}

void Simulation::sample() {
    const auto& steps = series.columns[1];
    if (!steps.empty() && steps.back() == static_cast<double>(step)) return;  // already taken
    if (partition)
        series.append(partition->sample(*this));
    else
        series.append(sample_observables(time(), step, p, pairs, ws, sets, observe));
}

void Simulation::sample_final_state() {
    // Symplectic Euler evaluates the forces of step n at the start of the next step; to close
    // the series at the last step, evaluate them now and put the contact history back, so the
    // next step evaluates exactly the same forces again (and does not sample twice). The pair
    // states then no longer say which histories are zero: `unknown` lets the next evaluation
    // zero every open pair, as the uninterrupted run has them.
    const std::vector<ShearHistory> saved = pairs.history;
    anchor_tethers();
    compute_forces(p, ff, bonds, pairs, dt, ws);
    pairs.history = saved;
    sample();
    std::fill(ws.pair_state.begin(), ws.pair_state.end(), PairState::unknown);
}

namespace {

// The per-particle test after a drift: finite, below the speed limit (else a blow-up), and
// whether it moved more than half the skin since the pair list was built (then rebuild).
struct StepCheck {
    double speed_limit2 = 0.0;
    double rebuild_d2 = 0.0;

    StepCheck(double speed_limit, double skin)
        : speed_limit2(speed_limit * speed_limit), rebuild_d2(0.25 * skin * skin) {}
    // Sets `bad` (max index of a failing particle) and `rebuild`.
    void operator()(const Particles& p, const PairList& pairs, Index i, Index& bad,
                    bool& rebuild) const {
        const double v2 = p.v.col(i).squaredNorm();
        const double w2 = p.w.col(i).squaredNorm() * p.radius[i] * p.radius[i];
        const double d2 = (p.x.col(i) - pairs.x_at_build.col(i)).squaredNorm();
        const bool finite = std::isfinite(v2) && std::isfinite(w2) && std::isfinite(d2);
        if (!finite || v2 > speed_limit2 || w2 > speed_limit2) bad = std::max(bad, i);
        if (d2 > rebuild_d2) rebuild = true;
    }
    // The same test for the moving particles (inv_mass > 0) of [lo, hi), in one vectorisable
    // loop with the same arithmetic.
    void moving(const Particles& p, const PairList& pairs, Index lo, Index hi, Index& bad,
                bool& rebuild) const {
        const double* __restrict x = p.x.data();
        const double* __restrict xb = pairs.x_at_build.data();
        const double* __restrict v = p.v.data();
        const double* __restrict w = p.w.data();
        const double* __restrict r = p.radius.data();
        const double* __restrict inv_mass = p.inv_mass.data();
        Index worst = bad;
        int far = rebuild ? 1 : 0;
#pragma omp simd reduction(max : worst) reduction(| : far)
        for (Index i = lo; i < hi; ++i) {
            const Index c = 3 * i;
            const double v2 = (v[c] * v[c] + v[c + 1] * v[c + 1]) + v[c + 2] * v[c + 2];
            const double w2 =
                ((w[c] * w[c] + w[c + 1] * w[c + 1]) + w[c + 2] * w[c + 2]) * r[i] * r[i];
            const double dx = x[c] - xb[c], dy = x[c + 1] - xb[c + 1], dz = x[c + 2] - xb[c + 2];
            const double d2 = (dx * dx + dy * dy) + dz * dz;
            const bool finite = std::isfinite(v2) & std::isfinite(w2) & std::isfinite(d2);
            const bool moves = inv_mass[i] > 0.0;
            const bool failed = moves & (!finite | (v2 > speed_limit2) | (w2 > speed_limit2));
            worst = failed ? std::max(worst, i) : worst;
            far |= static_cast<int>(moves & (d2 > rebuild_d2));
        }
        bad = worst;
        rebuild = far != 0;
    }
};

}  // namespace

void Simulation::check_and_maybe_rebuild() {
    // One pass: finiteness, speed limit (blow-up) and displacement since the build.
    const Index n = p.size();
    const StepCheck check(speed_limit, pairs.skin);
    Index bad = -1;
    bool rebuild = false;
#pragma omp parallel for schedule(static) reduction(max : bad) reduction(|| : rebuild)
    for (Index i = 0; i < n; ++i) check(p, pairs, i, bad, rebuild);
    if (bad >= 0) report_blow_up();
    if (rebuild) rebuild_pairs();
}

void Simulation::fused_euler_step(bool take_sample) {
    // Symplectic Euler: forces, the sample (if any), kick, drift and the per-particle check in
    // one parallel region. The arithmetic is that of compute_forces, sample, update_servos,
    // integrate_after_force and check_and_maybe_rebuild run one after the other, so the result
    // is bit for bit the same as the unfused step. Prescribed particles are checked after they
    // are placed, as in the unfused step. The sample reads the forces and the state before the
    // kick, as the unfused step takes it (the servos, which it reads, move after the region).
    const Index n = p.size();
    const StepCheck check(speed_limit, pairs.skin);
    anchor_tethers();
    size_workspace(pairs, bonds, n, ws);
    Index bad = -1;
    bool rebuild = false;
    std::exception_ptr sample_failure;
#pragma omp parallel reduction(max : bad) reduction(|| : rebuild)
    {
        pair_and_bond_phase(p, ff, bonds, pairs, dt, ws);
#pragma omp barrier
        // Stage by stage over this thread's particles (the same ones in every stage).
        const auto [lo, hi] = static_share(n);
        gather_particles(lo, hi, p, ff, bonds, pairs, ws);
        if (take_sample) {  // the same on every thread
#pragma omp barrier
#pragma omp single
            try {  // an exception must not leave the parallel region
                sample();
            } catch (...) {
                sample_failure = std::current_exception();
            }
        }
        kick_drift_range(p, lo, hi, dt, dt);
        check.moving(p, pairs, lo, hi, bad, rebuild);
    }
    if (sample_failure) std::rethrow_exception(sample_failure);
    update_all_servos();
    ++step;
    for (const BoundarySet& b : sets) place(b, p, time());
    for (Index i : prescribed) check(p, pairs, i, bad, rebuild);
    if (bad >= 0) report_blow_up();
    if (rebuild) rebuild_pairs();
}

void Simulation::unfused_euler_step(bool take_sample) {
    anchor_tethers();
    compute_forces(p, ff, bonds, pairs, dt, ws);
    if (take_sample) sample();
    update_all_servos();
    integrate_after_force(integrator, p, dt);
    ++step;
    for (const BoundarySet& b : sets) place(b, p, time());
}

void Simulation::partitioned_euler_step(bool take_sample) {
    // The unfused sequence of symplectic Euler (the same bits as the fused step), with the
    // ghosts given their owners' state before the check, so that the check, the blow-up test
    // and the rebuild see on every rank what the whole run sees.
    unfused_euler_step(take_sample);
    partition->exchange(*this);
    const StepCheck check(speed_limit, pairs.skin);
    Index bad = -1;
    bool rebuild = false;
    const Index n = p.size();
#pragma omp parallel for schedule(static) reduction(max : bad) reduction(|| : rebuild)
    for (Index i = 0; i < n; ++i) check(p, pairs, i, bad, rebuild);
    const StepVerdict verdict = partition->agree({bad >= 0, rebuild, stop_requested()});
    stop_agreed = verdict.stop;
    if (bad >= 0) report_blow_up();
    if (verdict.failed)
        throw NumericalError("blow-up at step " + std::to_string(step) +
                             " on another rank of this run (its rank names the particle)");
    if (verdict.rebuild) partition->rebuild(*this);
}

void Simulation::report_blow_up() const {
    // Name the first offending particle (serial, only on failure).
    for (Index i = 0; i < p.size(); ++i) {
        const char* what = nullptr;
        double value = 0.0;
        if (!p.x.col(i).allFinite())
            what = "position", value = p.x.col(i).norm();
        else if (!p.v.col(i).allFinite())
            what = "velocity", value = p.v.col(i).norm();
        else if (!p.w.col(i).allFinite())
            what = "angular velocity", value = p.w.col(i).norm();
        else if (p.v.col(i).norm() > speed_limit)
            what = "speed", value = p.v.col(i).norm();
        else if (p.w.col(i).norm() * p.radius[i] > speed_limit)
            what = "surface speed (w r)", value = p.w.col(i).norm() * p.radius[i];
        if (!what) continue;
        std::ostringstream msg;
        msg << "blow-up at step " << step << " (t = " << time() << "): particle id " << p.id[i]
            << " " << what << " = " << value << " (limit " << speed_limit
            << ": 5% of the smallest radius per step); dt = " << dt
            << " is too large for the contact stiffness, or the scene is unstable";
        throw NumericalError(msg.str());
    }
    // The check above tests squared values; at the rounding edge the norms may not exceed.
    std::ostringstream msg;
    msg << "blow-up at step " << step << " (t = " << time()
        << "): a particle reached the speed limit " << speed_limit << " (dt = " << dt << ")";
    throw NumericalError(msg.str());
}

void Simulation::rebuild_pairs() {
    PairList fresh;
    build_pair_list(p, p.x, box, skin, exclusions, pairs, fresh);
    pairs = std::move(fresh);
}

void Simulation::set_skin(double s) {
    skin = s;
    if (pairs.skin > 0 && pairs.skin != s) rebuild_pairs();
}

void Simulation::advance(std::int64_t steps,
                         const std::function<void(const Simulation&)>& progress) {
    // Samples are taken where forces and positions belong to the same instant: for symplectic
    // Euler right after the force evaluation of step n (velocities are then v(t_n - dt/2)); for
    // velocity Verlet at the end of the step.
    // Fixed during a call: who is prescribed, and the blow-up speed limit.
    prescribed.clear();
    for (Index i = 0; i < p.size(); ++i)
        if (p.inv_mass[i] == 0.0) prescribed.push_back(i);
    const double smallest =
        partition ? partition->smallest_radius() : (p.size() > 0 ? p.radius.minCoeff() : 1.0);
    speed_limit = 0.05 * smallest / dt;
    if (partition && integrator != Integrator::symplectic_euler)
        throw ConfigError("a run spread over ranks integrates with symplectic_euler only, not " +
                          integrator_name(integrator));
    for (std::int64_t s = 0; s < steps; ++s) {
        // Between two steps: the state is whole. Over ranks, every rank stops at the same step.
        if (partition ? stop_agreed : stop_requested())
            throw Interrupted("stopped by " + stop_signal_name() + " at step " +
                              std::to_string(step) + " (t = " + std::to_string(time()) + ")");
        const bool take_sample = step % sample_every == 0 || dense(time());
        if (partition) {
            partitioned_euler_step(take_sample);
        } else if (integrator == Integrator::symplectic_euler && fuse_steps) {
            fused_euler_step(take_sample);
        } else if (integrator == Integrator::velocity_verlet) {
            integrate_before_force(integrator, p, dt);
            ++step;
            for (const BoundarySet& b : sets) place(b, p, time());
            check_and_maybe_rebuild();
            anchor_tethers();
            compute_forces(p, ff, bonds, pairs, dt, ws);
            update_all_servos();
            integrate_after_force(integrator, p, dt);
            if (step % sample_every == 0 || dense(time())) sample();
        } else {
            unfused_euler_step(take_sample);
            check_and_maybe_rebuild();
        }
        if (progress && step % 1000 == 0) progress(*this);
    }
    if (integrator == Integrator::symplectic_euler && steps > 0 &&
        (step % sample_every == 0 || dense(time())))
        sample_final_state();
}

}  // namespace gouge
