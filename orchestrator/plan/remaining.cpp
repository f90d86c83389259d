#include "plan/remaining.hpp"

#include "plan/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace gouge::plan {

namespace {

// The step in a checkpoint's name (".../cp_000000133330.h5"), or -1.
double checkpoint_step(const std::string& path) {
    const std::string name = std::filesystem::path(path).filename().string();
    if (name.rfind("cp_", 0) != 0 || name.size() < 15) return -1;
    return std::atof(name.substr(3, 12).c_str());
}

}  // namespace

RemainingWork remaining_work(const campaign::Spec& spec, const std::vector<db::RunRow>& runs,
                             db::Store& store) {
    RemainingWork out;
    const double dt = time_step(spec);
    const double perturbed_steps = (run_end(spec, 0.0) + spec.vibration.fork_lead) / dt;
    for (size_t k = 0; k < spec.pressures_mpa.size(); ++k) {
        const double p = spec.pressures_mpa[k];
        const db::RunRow *con = nullptr, *ref = nullptr;
        for (const auto& r : runs) {
            if (std::abs(r.pressure_mpa - p) > 1e-9) continue;
            if (r.kind == "consolidate") con = &r;
            if (r.kind == "reference") ref = &r;
            if (r.kind == "perturbed" && r.state != "done")
                out.steps += perturbed_steps * (1 - r.progress);
        }
        if (!con || !ref) continue;
        double chain = 0, start = 0;
        if (con->state != "done") {
            chain += spec.consolidation.max_time / dt * (1 - con->progress);
            out.upper_bound = true;
        } else {
            start = std::round(store.time_end(con->id) / dt);
        }
        if (ref->state != "done") {
            const double from = checkpoint_step(ref->checkpoint);
            chain += std::round(spec.shear.duration / dt) - (from > start ? from - start : 0.0);
        }
        const campaign::TimesRule& rule = spec.times[k];
        const int times = rule.listed.empty() ? rule.count : static_cast<int>(rule.listed.size());
        for (int i = 0; i < times; ++i)  // catch-up, on average half a checkpoint spacing
            if (!store.fork_point(ref->id, i)) out.steps += 0.5 * checkpoint_spacing(spec) / dt;
        out.steps += chain;
        out.longest_chain = std::max(out.longest_chain, chain);
    }
    return out;
}

MeasuredRate measured_rate(const std::vector<db::RunRow>& runs, bool in_flight,
                           double min_seconds) {
    MeasuredRate out;
    for (const bool running : {true, false}) {
        if (running && !in_flight) continue;
        double steps = 0, seconds = 0;
        std::int64_t particles = 0;
        for (const auto& r : runs) {
            if (r.state != (running ? "running" : "done") || r.seconds <= 0 || r.steps <= 0)
                continue;
            steps += static_cast<double>(r.steps);
            seconds += r.seconds;
            particles = std::max(particles, r.particles);
        }
        if (seconds <= 0 || particles <= 0 || (running && seconds < min_seconds)) continue;
        out.steps_per_second = steps / seconds;
        out.particles = particles;
        out.from_running = running;
        return out;
    }
    return out;
}

double eta_seconds(const RemainingWork& work, double rate, int slots) {
    if (rate <= 0) return NAN;
    return std::max(work.steps / (rate * std::max(1, slots)), work.longest_chain / rate);
}

}  // namespace gouge::plan
