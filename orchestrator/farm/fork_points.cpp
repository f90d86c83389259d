// The fork-point stage (farm/stages.hpp): a fork point is made as soon as the reference has run
// past its vibration time, so forks start while a long reference still runs.
#include "farm/stages.hpp"
#include "io/run_file.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace gouge::farm {

namespace fs = std::filesystem;

bool fork_point_ready(const Study& study, const PressureStages& ps, int index) {
    const auto f = study.store.fork_point(ps.reference, index);
    return f && fs::exists(study.layout.absolute(f->checkpoint));
}

std::vector<Job> fork_point_jobs(const Study& study, const PressureStages& ps) {
    std::vector<Job> jobs;
    const campaign::Spec& spec = study.spec;
    for (int i = 0; i < static_cast<int>(ps.t_prime.size()); ++i) {
        if (std::isnan(ps.t_prime[i])) continue;
        ForkPointJob job;
        job.reference = ps.reference;
        job.index = i;
        const std::string key = job_key(job);
        if (study.in_flight.count(key) || study.fork_failed.count(key)) continue;
        // Past t' itself: the fork point's mu and shear stress are read there.
        if (fork_point_ready(study, ps, i) || !reference_reached(study, ps, ps.t_prime[i]))
            continue;
        job.pressure_mpa = ps.pressure_mpa;
        job.start = study.layout.absolute(study.row(ps.consolidate).output);
        for (const auto& [t, path] : plan::reference_checkpoints(spec, study.layout, ps.reference))
            job.checkpoints.push_back({path.string(), t});
        job.t_prime = ps.t_prime[i];
        job.fork_time = spec.vibration.fork_time(ps.t_prime[i]);
        job.out = study.layout.fork_file(ps.reference, i);
        jobs.push_back(job);
    }
    return jobs;
}

std::optional<Series> checkpoint_series_past(const Study& study, const std::string& reference,
                                             double t) {
    for (const auto& [time, path] :
         plan::reference_checkpoints(study.spec, study.layout, reference)) {
        if (time < t - time_tolerance) continue;  // a checkpoint is at or after its last sample
        Series s = read_series(path.string());
        if (!s.column("time").empty() && s.column("time").back() >= t - time_tolerance) return s;
    }
    return std::nullopt;
}

Series reference_series_past(const Study& study, const std::string& reference, double t) {
    if (auto s = checkpoint_series_past(study, reference, t)) return *std::move(s);
    if (!study.done(reference))
        throw std::runtime_error("reference " + reference +
                                 " is still running and none of its checkpoints holds a sample "
                                 "at or after t = " +
                                 std::to_string(t));
    return read_series(study.layout.absolute(study.row(reference).output));
}

db::ForkPoint fork_point_of(const Study& study, const ForkPointJob& job) {
    db::ForkPoint f;
    f.reference_id = job.reference;
    f.vibration_index = job.index;
    f.t_prime = job.t_prime;
    f.fork_time = job.fork_time;
    f.checkpoint = study.layout.relative(job.out);
    const Series ref = reference_series_past(study, job.reference, job.t_prime);
    const auto& t = ref.column("time");
    size_t best = 0;  // the sample nearest t' (the first of two as near)
    for (size_t k = 0; k < t.size(); ++k)
        if (std::abs(t[k] - f.t_prime) < std::abs(t[best] - f.t_prime)) best = k;
    f.mu = ref.column("mu")[best];
    f.shear_stress = ref.column("shear_stress")[best];
    return f;
}

}  // namespace gouge::farm
