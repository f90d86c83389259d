#include "engine/runner.hpp"

#include "core/errors.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>
#include <unistd.h>

namespace gouge {

std::string checkpoint_path(const std::string& prefix, std::int64_t step) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "_%012lld.h5", static_cast<long long>(step));
    return prefix + buf;
}

namespace {

// The last sample against a settle rule: normal stress, kinetic energy per gouge particle; with
// no sample yet (zero steps of symplectic Euler take none) both NaN, neither holding.
struct SettleState {
    double sigma, ke;
    bool stress_ok, energy_ok;
};

SettleState judge_settle(const Simulation& sim, const SettleRule& rule, size_t gouge_count) {
    if (sim.series.rows() == 0) return {NAN, NAN, false, false};
    const double sigma = sim.series.column("normal_stress").back();
    const double ke = sim.series.column("kinetic_energy").back() /
                      static_cast<double>(std::max<size_t>(gouge_count, 1));
    return {sigma, ke, std::abs(sigma - rule.stress) <= rule.tolerance * rule.stress,
            ke <= rule.kinetic_energy};
}

// A run with a settle rule that ended unsettled: a run of zero steps (nothing to judge) and one
// accepted on its stress warn, any other fails.
void report_unsettled(const Simulation& sim, const RunRequest& req, const SettleState& st) {
    const SettleRule& rule = *req.settle;
    const bool speaks = !sim.partition || sim.partition->writes_files();  // one rank warns
    if (req.steps == 0) {
        if (speaks)
            std::cerr << "[warn] " << req.label
                      << ": zero steps, so not settled (t = " << sim.time()
                      << "): the state as it was, the settle rule not judged\n";
        return;
    }
    std::ostringstream state;
    state << "normal stress " << st.sigma << " (target " << rule.stress << " +- "
          << 100 * rule.tolerance << "%), kinetic energy per gouge particle " << st.ke << " (below "
          << rule.kinetic_energy << " wanted)";
    if (!(rule.accept_stress_at_limit && st.stress_ok)) {
        std::ostringstream msg;
        msg << req.label << ": did not settle within " << req.steps << " steps (t = " << sim.time()
            << "): " << state.str();
        throw NumericalError(msg.str());
    }
    if (!speaks) return;
    std::cerr << "[warn] " << req.label << ": not settled at the step cap (t = " << sim.time()
              << "), accepted on the stress alone (at_limit: accept_stress): " << state.str()
              << "\n";
}

// Writes the run file of the whole run. Spread over ranks: the whole state gathered from every
// rank, written by one, and its success agreed, so that a failed write (a full disk) stops every
// rank with the writer's error.
void write_whole_run_file(const std::string& path, const Simulation& sim,
                          const nlohmann::json& scene, const Provenance& prov) {
    if (!sim.partition) {
        write_run_file(path, sim, scene, prov);
        return;
    }
    const Simulation whole = sim.partition->whole(sim);
    std::exception_ptr failure;
    if (sim.partition->writes_files()) {
        try {
            write_run_file(path, whole, scene, prov);
        } catch (...) {
            failure = std::current_exception();
        }
    }
    StepVerdict mine;
    mine.failed = failure != nullptr;
    const bool failed = sim.partition->agree(mine).failed;
    if (failure) std::rethrow_exception(failure);
    if (failed) throw IoError(path + ": the rank writing it failed (its error names the cause)");
}

// The steps at which to write a checkpoint, in order, and the last step.
std::set<std::int64_t> checkpoint_steps(const Simulation& sim, const RunRequest& req) {
    const std::int64_t first = sim.step, last = sim.step + req.steps;
    std::set<std::int64_t> stops;
    for (double t : req.checkpoint_at) {
        const auto s = static_cast<std::int64_t>(std::llround(t / sim.dt));
        if (s > first && s <= last) stops.insert(s);
    }
    if (req.checkpoint_every > 0) {
        const auto every = std::max<std::int64_t>(1, std::llround(req.checkpoint_every / sim.dt));
        for (std::int64_t s = (first / every + 1) * every; s <= last; s += every) stops.insert(s);
    }
    stops.insert(last);
    return stops;
}

}  // namespace

RunSummary execute_run(Simulation& sim, const nlohmann::json& scene, const Provenance& prov,
                       const RunRequest& req) {
    using clock = std::chrono::steady_clock;
    RunSummary summary;
    const std::int64_t first = sim.step, last = sim.step + req.steps;
    const std::set<std::int64_t> stops = checkpoint_steps(sim, req);

    const Particles& all = sim.whole_particles();
    const bool speaks = !sim.partition || sim.partition->writes_files();
    const bool tty = isatty(STDERR_FILENO) != 0;
    const auto start = clock::now();
    auto last_report = start;
    auto progress = [&](const Simulation& s) {
        if (req.progress_seconds <= 0 || !speaks) return;
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_report).count() < req.progress_seconds) return;
        last_report = now;
        const double elapsed = std::chrono::duration<double>(now - start).count();
        const double done = static_cast<double>(s.step - first);
        const double rate = done / std::max(elapsed, 1e-9);
        const double eta = static_cast<double>(last - s.step) / std::max(rate, 1e-9);
        const double mu = s.series.rows() ? s.series.column("mu").back() : NAN;
        const double sigma = s.series.rows() ? s.series.column("normal_stress").back() : NAN;
        const double ke = s.series.rows() ? s.series.column("kinetic_energy").back() : NAN;
        char line[256];
        std::snprintf(line, sizeof line,
                      "[info] %s step=%lld t=%.6g mu=%.4f sigma=%.4g K=%.3g %.0f steps/s %.3g "
                      "particle-steps/s "
                      "%.0f%% eta=%.0fs",
                      req.label.c_str(), static_cast<long long>(s.step), s.time(), mu, sigma, ke,
                      rate, rate * all.size(), 100.0 * done / std::max<double>(1, req.steps), eta);
        std::cerr << line << (tty ? "\r" : "\n") << std::flush;
    };

    // Settling is judged on samples: the run goes on in chunks of sample_every steps.
    std::int64_t settled_since = -1;
    size_t gouge_count = 0;
    for (const Group& g : all.group) gouge_count += g.kind == Kind::gouge ? 1 : 0;
    auto settle_state = [&]() { return judge_settle(sim, *req.settle, gouge_count); };
    auto settled = [&]() {
        const SettleState st = settle_state();
        if (!st.stress_ok || !st.energy_ok) {
            settled_since = -1;
            return false;
        }
        if (settled_since < 0) settled_since = sim.step;
        return static_cast<double>(sim.step - settled_since) * sim.dt >= req.settle->hold;
    };

    for (std::int64_t stop : stops) {
        if (req.settle) {
            while (sim.step < stop && !summary.settled) {
                sim.advance(std::min(sim.sample_every, stop - sim.step), progress);
                summary.settled = settled();
            }
        } else {
            sim.advance(stop - sim.step, progress);
        }
        if (stop == last || summary.settled) break;
        const std::string path = checkpoint_path(req.checkpoint_prefix, stop);
        write_whole_run_file(path, sim, scene, prov);
        summary.checkpoints.push_back(path);
        if (req.on_checkpoint) req.on_checkpoint(path, stop);
    }
    if (tty && req.progress_seconds > 0 && speaks) std::cerr << "\n";
    summary.steps = sim.step - first;
    summary.seconds = std::chrono::duration<double>(clock::now() - start).count();
    summary.particle_steps_per_second =
        static_cast<double>(summary.steps) * all.size() / std::max(summary.seconds, 1e-9);
    if (req.settle && !summary.settled) report_unsettled(sim, req, settle_state());
    if (!req.out.empty()) write_whole_run_file(req.out, sim, scene, prov);
    return summary;
}

}  // namespace gouge
