// The perturbed-run stage (farm/stages.hpp): per fork point the control first, then the other
// amplitudes and the twins, measured against it; clock-advance runs once the reference is done
// (they run until just past its next slip).
#include "farm/stages.hpp"
#include "io/run_file.hpp"
#include "measure/measures.hpp"
#include "measure/slips.hpp"

#include <cmath>

namespace gouge::farm {

namespace {

// Until `margin` after the reference's next slip, if it slips within the horizon.
std::optional<double> clock_advance_until(Study& study, PressureStages& ps, double t_prime) {
    const campaign::Spec& spec = study.spec;
    const double t_slip =
        measure::next_slip(study.reference_series(ps), plan::window_end(spec, t_prime));
    const double end = plan::run_end(spec, t_prime);
    if (std::isfinite(t_slip) && t_slip <= end + spec.clock.horizon)
        return std::max(end, t_slip + spec.clock.margin);
    return std::nullopt;
}

bool perturbed_ready(const Study& study, const PressureStages& ps, const db::RunRow& r,
                     const db::RunRow* control) {
    if (r.state != "pending" || study.in_flight.count(r.id)) return false;
    // Every other run is measured against the control: it goes first.
    if (!is_control(r) && (!control || control->state != "done")) return false;
    return !continues_to_next_slip(r) || study.done(ps.reference);
}

}  // namespace

std::vector<Job> perturbed_jobs(Study& study, PressureStages& ps) {
    std::vector<Job> jobs;
    for (int i = 0; i < static_cast<int>(ps.t_prime.size()); ++i) {
        if (std::isnan(ps.t_prime[i]) || !fork_point_ready(study, ps, i)) continue;
        const auto fork = study.store.fork_point(ps.reference, i);
        const db::RunRow* control = study.control(ps.reference, i);
        for (const db::RunRow* r : study.perturbed_runs(ps.reference, i)) {
            if (!perturbed_ready(study, ps, *r, control)) continue;
            const PerturbedJob job{r->id,
                                   ps.pressure_mpa,
                                   study.layout.absolute(fork->checkpoint),
                                   *r->amplitude,
                                   r->twin.value_or(0),
                                   ps.t_prime[i],
                                   i,
                                   study.layout.run_file(r->id)};
            if (continues_to_next_slip(*r))
                jobs.push_back(ClockAdvanceJob{job, clock_advance_until(study, ps, ps.t_prime[i])});
            else
                jobs.push_back(job);
        }
    }
    return jobs;
}

db::Measures measure_perturbed(Study& study, const PerturbedJob& job, bool clock_advance) {
    const campaign::Spec& spec = study.spec;
    const db::RunRow& row = study.row(job.run);
    const Series perturbed = read_series(job.out);
    const db::RunRow* control = study.control(*row.parent, *row.vibration_index);
    const Series against = is_control(row) || !control
                               ? perturbed
                               : read_series(study.layout.absolute(control->output));
    db::Measures m = measure::against_control(
        perturbed, against, plan::window_begin(spec, job.t_prime),
        plan::window_end(spec, job.t_prime), plan::model_stress(row.pressure_mpa),
        plan::run_end(spec, job.t_prime), 1.0 / spec.vibration.frequency);
    if (clock_advance) {
        // After W: during it mu swings with the vibration itself (reversibly).
        const double from = plan::window_end(spec, job.t_prime);
        m.next_slip = measure::next_slip(perturbed, from);
        if (PressureStages* ps = study.pressure_of_reference(*row.parent))
            m.ref_next_slip = measure::next_slip(study.reference_series(*ps), from);
        m.clock_advance = m.ref_next_slip - m.next_slip;
    }
    return m;
}

}  // namespace gouge::farm
