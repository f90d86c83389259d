#pragma once
// The scheduler's stages, in the order of the stage graph (plan/plan.hpp). Each decides what of
// its pressure is ready, builds its jobs, and records their results; the scheduler
// (farm/scheduler.hpp) submits the jobs while the farm has free slots and routes each event to
// the stage of its job.
//
//   consolidation   pending -> a job; done: the start of shear is its end time
//   reference       once consolidated -> a job (resuming from its latest checkpoint)
//   vibration times listed: once consolidated; picked: once the reference is done (or, with
//                   "pick": "online", from each new checkpoint of the running reference)
//   fork points     once a reference checkpoint holds a sample at or past t' (or it is done)
//   regime          a finished reference's class, recorded with it (farm/regime_stage.cpp)
//   perturbed runs  once their fork point exists, the control first, then the others (measured
//                   against it); a clock-advance run once the reference is done

#include "farm/jobs.hpp"
#include "farm/study.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <vector>

namespace gouge::farm {

std::vector<Job> consolidation_jobs(const Study& study, const PressureStages& ps);
std::vector<Job> reference_jobs(const Study& study, const PressureStages& ps);

// Fixes the pressure's vibration times once they can be (records t' on its perturbed rows), and
// deletes the fork checkpoints no fork starts from once the reference is done.
void settle_vibration_times(Study& study, PressureStages& ps);
// Times closer than this are the same time (a checkpoint's or a sample's against t).
inline constexpr double time_tolerance = 1e-12;
// The series of the reference's first checkpoint whose last sample is at or after t (within
// time_tolerance); none while no checkpoint on disk holds one. A checkpoint can be written up to
// sample_every - 1 steps after its last sample, so its own time is not enough.
std::optional<Series> checkpoint_series_past(const Study& study, const std::string& reference,
                                             double t);
// Whether the reference has run past time t: done, or checkpoint_series_past finds a series.
bool reference_reached(const Study& study, const PressureStages& ps, double t);
// The reference's series up to a sample at or after t: checkpoint_series_past's, else (only once
// the reference is done) its run file's; throws while the reference runs and no checkpoint holds
// one. Each is a prefix of the finished run's series, bit for bit.
Series reference_series_past(const Study& study, const std::string& reference, double t);

std::vector<Job> fork_point_jobs(const Study& study, const PressureStages& ps);
// The fork point made by `job`, with the reference's mu and shear stress at t' (the sample
// nearest t', from the first reference checkpoint that holds a sample at or after t', else from
// the reference's run file).
db::ForkPoint fork_point_of(const Study& study, const ForkPointJob& job);
// Whether fork point `index` of the pressure is recorded and its file is on disk.
bool fork_point_ready(const Study& study, const PressureStages& ps, int index);

std::vector<Job> perturbed_jobs(Study& study, PressureStages& ps);
// The measures of a finished perturbed or clock-advance run (`out`: its run file) against its
// control (measure/measures.hpp).
db::Measures measure_perturbed(Study& study, const PerturbedJob& job, bool clock_advance);

// The regime of a finished reference from its run file `out` (measure/regime_class.hpp), and the
// same with a [warn] line instead of an error when it cannot be measured.
db::Regime reference_regime(const Study& study, const PressureStages& ps, const std::string& out);
std::optional<db::Regime> regime_of_finished(const Study& study, const PressureStages& ps,
                                             const std::string& out);
// Records the regime of every finished reference that has none (a folder begun before schema 4).
void record_missing_regimes(Study& study);

// Deletes a finished reference's fork checkpoints (shear.fork_checkpoint_every) that no fork
// starts from; the regular ones (checkpoint_every) and the latest stay.
void prune_fork_checkpoints(const Study& study, const PressureStages& ps);

}  // namespace gouge::farm
