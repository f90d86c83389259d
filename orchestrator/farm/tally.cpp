// The totals a campaign ends with (farm/scheduler.hpp): runs by state, and the particle-steps of
// the campaign against those of the naive one, whose every perturbed run shears from the
// consolidated state to the end of its window.
#include "farm/scheduler.hpp"

#include <cmath>

namespace gouge::farm {

namespace {

// The particle-steps of a finished run; a resumed reference counts its whole shear.
double run_steps(const Study& study, const db::RunRow& r, double dt) {
    double steps = static_cast<double>(r.steps);  // the last attempt's
    if (r.kind == "reference" && r.parent) {
        const double span = study.store.time_end(r.id) - study.store.time_end(*r.parent);
        if (span > 0) steps = std::round(span / dt);
    }
    return steps * static_cast<double>(r.particles);
}

}  // namespace

CampaignTotals tally(const Study& study) {
    const campaign::Spec& spec = study.spec;
    const double dt = plan::time_step(spec);
    CampaignTotals out;
    for (const auto& [id, r] : study.rows) {
        if (r.state == "done")
            ++out.done;
        else if (r.state == "failed")
            ++out.failed;
        else
            ++out.not_run;
        if (r.state != "done") continue;
        const double steps = run_steps(study, r, dt);
        out.particle_steps += steps;
        if (r.kind != "perturbed")  // the naive campaign needs these too
            out.naive_particle_steps += steps;
        if (r.kind == "perturbed" && r.t_prime) {
            const PressureStages* ps = nullptr;
            for (const auto& q : study.pressures)
                if (q.reference == r.parent) ps = &q;
            const double shear_start = ps ? study.store.time_end(ps->consolidate) : 0;
            out.naive_particle_steps +=
                (plan::run_end(spec, *r.t_prime) - shear_start) / dt * r.particles;
        }
    }
    // Each fork's catch-up from the nearest reference checkpoint before it.
    for (const auto& ps : study.pressures)
        for (double t_prime : ps.t_prime) {
            if (std::isnan(t_prime)) continue;
            const double lead =
                std::fmod(spec.vibration.fork_time(t_prime) - study.store.time_end(ps.consolidate),
                          plan::checkpoint_spacing(spec));
            out.particle_steps += lead / dt * study.row(ps.reference).particles;
        }
    return out;
}

}  // namespace gouge::farm
