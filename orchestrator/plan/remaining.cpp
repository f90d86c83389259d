#include "plan/remaining.hpp"

#include "plan/plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

namespace gouge::plan {

namespace {

// The step in a checkpoint's name (".../cp_000000133330.h5"), or -1.
double checkpoint_step(const std::string& path) {
    const std::string name = std::filesystem::path(path).filename().string();
    if (name.rfind("cp_", 0) != 0 || name.size() < 15) return -1;
    return std::atof(name.substr(3, 12).c_str());
}

}  // namespace

namespace {

// The steps left of a consolidation (at its max_time: an upper bound) or 0 once done.
double consolidation_left(const campaign::Spec& spec, const db::RunRow& con, double dt) {
    return con.state == "done" ? 0.0 : spec.consolidation.max_time / dt * (1 - con.progress);
}

// The steps left of a reference, less what its latest checkpoint says is done.
double reference_left(const campaign::Spec& spec, const db::RunRow& con, const db::RunRow& ref,
                      db::Store& store, double dt) {
    if (ref.state == "done") return 0.0;
    const double start = con.state == "done" ? std::round(store.time_end(con.id) / dt) : 0.0;
    const double from = checkpoint_step(ref.checkpoint);
    const ShearCell cell =
        shear_cell(spec, ref.pressure_mpa, ref.velocity.value_or(spec.shear.velocity));
    return std::round(cell.duration / dt) - (from > start ? from - start : 0.0);
}

}  // namespace

RemainingWork remaining_work(const campaign::Spec& spec, const std::vector<db::RunRow>& runs,
                             db::Store& store) {
    RemainingWork out;
    const double dt = time_step(spec);
    const double perturbed_steps = (run_end(spec, 0.0) + spec.vibration.fork_lead) / dt;
    std::map<std::string, const db::RunRow*> by_id;
    for (const auto& r : runs) by_id[r.id] = &r;
    for (const auto& r : runs) {
        if (r.kind == "perturbed" && r.state != "done")
            out.steps += perturbed_steps * (1 - r.progress);
        if (r.kind == "consolidate") {
            out.steps += consolidation_left(spec, r, dt);
            out.upper_bound = out.upper_bound || r.state != "done";
        }
        if (r.kind != "reference" || !r.parent || !by_id.count(*r.parent)) continue;
        const db::RunRow& con = *by_id.at(*r.parent);
        const double left = reference_left(spec, con, r, store, dt);
        out.steps += left;
        out.longest_chain = std::max(out.longest_chain, consolidation_left(spec, con, dt) + left);
        const auto k = static_cast<size_t>(
            std::find(spec.pressures_mpa.begin(), spec.pressures_mpa.end(), r.pressure_mpa) -
            spec.pressures_mpa.begin());
        if (k >= spec.times.size()) continue;
        const campaign::TimesRule& rule = spec.times[k];
        const int times = rule.listed.empty() ? rule.count : static_cast<int>(rule.listed.size());
        for (int i = 0; i < times; ++i)  // catch-up, on average half a checkpoint spacing
            if (!store.fork_point(r.id, i)) out.steps += 0.5 * checkpoint_spacing(spec) / dt;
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
