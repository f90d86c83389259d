// The vibration-times stage (farm/stages.hpp): listed times once the shear's start is known,
// picked ones from the finished reference's mu(t); then the fork checkpoints no fork needs go.
#include "farm/stages.hpp"
#include "io/run_file.hpp"
#include "plan/pick_times.hpp"

#include <cmath>
#include <filesystem>
#include <set>

namespace gouge::farm {

namespace fs = std::filesystem;

namespace {

void log_picked(const Study& study, const PressureStages& ps, const plan::PickRule& pick,
                const plan::PickResult& picked) {
    std::ostream& log = study.log;
    log << "[info] " << ps.pressure_mpa
        << " MPa: " << (picked.stick_slip ? "stick-slip" : "steady sliding") << " (" << picked.slips
        << " slips";
    if (pick.before_slip > 0)
        log << ", " << picked.before_slip << " of the times within " << study.spec.clock.horizon
            << " t0 before a slip";
    log << "); vibration times:";
    for (double t : picked.times) log << " " << t;
    log << "\n";
}

// Picked from the finished reference's mu(t) (plan/pick_times.hpp).
std::vector<double> picked_times(Study& study, PressureStages& ps) {
    const campaign::Spec& spec = study.spec;
    const campaign::TimesRule& rule = spec.times[ps.index];
    const Series& series = study.reference_series(ps);
    const double t_end = series.column("time").back();
    plan::PickRule pick{rule.count};
    if (std::abs(ps.pressure_mpa - spec.clock.pressure_mpa) < 1e-9) {
        // The clock advance's times: the reference's next slip past the extension's end,
        // within the horizon (the rule the runs are continued by, perturbed_jobs).
        pick.before_slip = spec.clock.times;
        pick.lead_min = plan::run_end(spec, 0.0);
        pick.lead_max = pick.lead_min + spec.clock.horizon;
    }
    const plan::PickResult picked =
        plan::pick_vibration_times(series, study.shear_start(ps) + rule.after,
                                   t_end - plan::window_end(spec, 0.0) - 0.01, pick);
    log_picked(study, ps, pick, picked);
    if (static_cast<int>(picked.times.size()) < rule.count)
        study.log << "[warn] " << ps.pressure_mpa << " MPa: only " << picked.times.size() << " of "
                  << rule.count << " vibration times could be picked\n";
    return picked.times;
}

void record_t_prime(Study& study, const PressureStages& ps) {
    for (const auto& [id, r] : study.rows) {
        if (r.kind != "perturbed" || r.parent != ps.reference || !r.vibration_index) continue;
        if (*r.vibration_index < static_cast<int>(ps.t_prime.size()) &&
            !std::isnan(ps.t_prime[*r.vibration_index]))
            study.store.set_t_prime(id, ps.t_prime[*r.vibration_index]);
    }
    study.refresh();
}

// Picked online (plan/pick_times.hpp: pick_online): the parts the reference has run past, in
// order; true once every part is decided.
bool pick_online_times(Study& study, PressureStages& ps) {
    const campaign::Spec& spec = study.spec;
    const campaign::TimesRule& rule = spec.times[ps.index];
    const double shear_start = study.shear_start(ps);
    const double t_to = shear_start + spec.shear.duration - plan::window_end(spec, 0.0) - 0.01;
    ps.t_prime.resize(static_cast<size_t>(rule.count), NAN);
    for (int k = ps.decided; k < rule.count; ++k) {
        const plan::OnlinePart part =
            plan::online_part(shear_start + rule.after, t_to, rule.count, k);
        if (!reference_reached(study, ps, part.decided_at)) return false;
        ps.t_prime[k] =
            plan::pick_online(reference_series_past(study, ps.reference, part.decided_at), part);
        ps.decided = k + 1;
        if (std::isnan(ps.t_prime[k]))
            study.log << "[warn] " << ps.pressure_mpa << " MPa: no vibration time in [" << part.from
                      << ", " << part.to << "] (picked online)\n";
        else
            study.log << "[info] " << ps.pressure_mpa << " MPa: vibration time " << k + 1 << " of "
                      << rule.count << " picked online: " << ps.t_prime[k] << "\n";
        record_t_prime(study, ps);
    }
    return true;
}

}  // namespace

void settle_vibration_times(Study& study, PressureStages& ps) {
    if (study.spec.references_only) {  // no vibration times, no fork checkpoints
        ps.times_known = ps.checkpoints_pruned = true;
        return;
    }
    if (!ps.times_known) {
        const campaign::TimesRule& rule = study.spec.times[ps.index];
        if (rule.online) {
            if (!study.done(ps.consolidate) || !pick_online_times(study, ps)) return;
        } else if (!rule.listed.empty() && study.done(ps.consolidate)) {
            const double shear_start = study.shear_start(ps);
            for (double t : rule.listed) ps.t_prime.push_back(shear_start + t);
        } else if (rule.listed.empty() && study.done(ps.reference)) {
            ps.t_prime = picked_times(study, ps);
        } else {
            return;
        }
        ps.times_known = true;
        record_t_prime(study, ps);
    }
    if (!ps.checkpoints_pruned && study.done(ps.reference)) {
        prune_fork_checkpoints(study, ps);
        ps.checkpoints_pruned = true;
    }
}

bool reference_reached(const Study& study, const PressureStages& ps, double t) {
    if (study.done(ps.reference)) return true;
    return checkpoint_series_past(study, ps.reference, t).has_value();
}

void prune_fork_checkpoints(const Study& study, const PressureStages& ps) {
    const campaign::Spec& spec = study.spec;
    if (spec.shear.fork_checkpoint_every <= 0) return;
    const double dt = plan::time_step(spec);
    const auto regular = std::max<std::int64_t>(1, std::llround(spec.shear.checkpoint_every / dt));
    const auto cps = plan::reference_checkpoints(spec, study.layout, ps.reference);
    std::set<fs::path> keep;
    for (double t : ps.t_prime) {  // the latest checkpoint at or before each fork time
        if (std::isnan(t)) continue;
        auto it = cps.upper_bound(spec.vibration.fork_time(t) + 1e-12);
        if (it != cps.begin()) keep.insert(std::prev(it)->second);
    }
    if (!cps.empty()) keep.insert(cps.rbegin()->second);
    int removed = 0;
    std::uintmax_t bytes = 0;
    for (const auto& [t, path] : cps) {
        const std::int64_t step = std::llround(t / dt);
        if (keep.count(path) || step % regular == 0) continue;
        std::error_code ec;
        const std::uintmax_t size = fs::file_size(path, ec);
        if (fs::remove(path, ec)) ++removed, bytes += ec ? 0 : size;
        fs::remove(fs::path(path).replace_extension(".xmf"), ec);  // its XDMF sidecar
    }
    if (removed > 0)
        study.log << "[info] " << ps.pressure_mpa << " MPa: deleted " << removed
                  << " fork checkpoints no fork starts from (" << bytes / 1000000 << " MB)\n";
}

}  // namespace gouge::farm
