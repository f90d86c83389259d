#include "farm/executor.hpp"

#include "core/errors.hpp"
#include "core/stop.hpp"
#include "engine/runner.hpp"
#include "farm/jobs.hpp"
#include "io/drive_reader.hpp"
#include "io/run_file.hpp"
#include "io/scene_loader.hpp"
#include "plan/plan.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace gouge::farm {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json result_of(const json& job, const Simulation& sim, const RunSummary& s,
               const Provenance& prov) {
    json r = job;
    r["event"] = "done";
    r["seconds"] = s.seconds;
    r["steps"] = s.steps;
    r["particles"] = sim.p.size();
    r["time_end"] = sim.time();
    r["provenance"] = {{"gouge_version", prov.gouge_version},
                       {"git_hash", prov.git_hash},
                       {"scene_hash", prov.scene_hash},
                       {"particle_steps_per_second", s.particle_steps_per_second}};
    return r;
}

std::int64_t steps_until(const Simulation& sim, double t) {
    return std::max<std::int64_t>(0, std::llround(t / sim.dt) - sim.step);
}

// The command line's speed settings on a loaded or restored run.
void apply_speed_settings(const campaign::Spec& spec, Simulation& sim) {
    if (spec.skin > 0) sim.set_skin(spec.skin);
}

// A run file or checkpoint read back, with the command line's speed settings.
RestoredRun restore(const campaign::Spec& spec, const std::string& path) {
    RestoredRun r = read_run_file(path);
    apply_speed_settings(spec, r.sim);
    return r;
}

// The reference's state at the start of shear: the consolidated state with the shear patch of
// `cell`.
RestoredRun shear_start(const campaign::Spec& spec, const std::string& consolidated,
                        const plan::ShearCell& cell) {
    RestoredRun r = restore(spec, consolidated);
    apply_drive_patch(r.sim, plan::shear_patch(spec, cell), "shear patch");
    r.sim.sample_every = spec.shear.sample_every;
    return r;
}

RunRequest request_for(const std::string& out, const char* label) {
    fs::create_directories(fs::path(out).parent_path());
    RunRequest req;
    req.out = out;
    req.progress_seconds = 0;
    req.label = label;
    return req;
}

void run(const campaign::Spec& spec, const ConsolidateJob& job, const json& event,
         const Emit& emit) {
    RunRequest req = request_for(job.out, "consolidate");
    const json scene = plan::consolidation_scene(spec, job.pressure_mpa);
    LoadedScene loaded = load_scene(scene, spec.file, spec.scene_folder);
    (void)check_time_step(loaded.sim, loaded.dt_safety, spec.file);  // warned by the preflight
    apply_speed_settings(spec, loaded.sim);
    loaded.sim.prepare();
    req.steps = loaded.steps;
    req.settle = loaded.settle;
    const Provenance prov = current_provenance(loaded.scene, job.run);
    const RunSummary s = execute_run(loaded.sim, loaded.scene, prov, req);
    emit(result_of(event, loaded.sim, s, prov));
}

void run(const campaign::Spec& spec, const ReferenceJob& job, const json& event, const Emit& emit) {
    RunRequest req = request_for(job.out, "reference");
    plan::ShearCell cell = plan::shear_cell(spec, job.pressure_mpa, spec.shear.velocity);
    if (job.velocity > 0) cell.velocity = job.velocity;
    if (job.servo_gain > 0) cell.servo_gain = job.servo_gain;
    RestoredRun r =
        job.resume.empty() ? shear_start(spec, job.start, cell) : restore(spec, job.resume);
    const std::int64_t first_step = r.sim.step;
    req.steps = steps_until(r.sim, job.until);
    const std::int64_t total = std::max<std::int64_t>(1, req.steps);
    req.checkpoint_every = spec.shear.checkpoint_every;
    req.checkpoint_at = job.checkpoint_at;
    req.checkpoint_prefix = job.checkpoint_prefix;
    // Steps and wall seconds of this attempt so far: `campaign status` takes its rate from
    // the runs in flight (the rate of what runs now, not of the stages done before).
    const auto started = std::chrono::steady_clock::now();
    req.on_checkpoint = [&](const std::string& path, std::int64_t step) {
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - started;
        emit({{"event", "progress"},
              {"job", event},
              {"checkpoint", path},
              {"progress", static_cast<double>(step - first_step) / total},
              {"steps", step - first_step},
              {"seconds", elapsed.count()},
              {"particles", r.sim.p.size()}});
    };
    const Provenance prov = current_provenance(r.scene, job.run);
    const RunSummary s = execute_run(r.sim, r.scene, prov, req);
    emit(result_of(event, r.sim, s, prov));
}

// Starts from the latest reference checkpoint at or before the fork time (or from the start of
// shear), and advances to the fork time: bit for bit the reference's state there.
void run(const campaign::Spec& spec, const ForkPointJob& job, const json& event, const Emit& emit) {
    RunRequest req = request_for(job.out, "fork");
    std::string best;
    double best_time = -1;
    for (const ReferenceCheckpoint& c : job.checkpoints)
        if (c.time <= job.fork_time + 1e-12 && c.time > best_time && fs::exists(c.path))
            best = c.path, best_time = c.time;
    RestoredRun r = best.empty()
                        ? shear_start(spec, job.start,
                                      plan::shear_cell(spec, job.pressure_mpa, spec.shear.velocity))
                        : restore(spec, best);
    req.steps = steps_until(r.sim, job.fork_time);
    const Provenance prov = current_provenance(r.scene, job.reference);
    const RunSummary s = execute_run(r.sim, r.scene, prov, req);
    emit(result_of(event, r.sim, s, prov));
}

// A perturbed run ends at the window's end plus the extension; a clock-advance run goes on to
// the scheduler's `until` (past the reference's next slip).
void run_perturbed(const campaign::Spec& spec, const PerturbedJob& job, std::optional<double> until,
                   const json& event, const Emit& emit) {
    RunRequest req = request_for(job.out, "perturbed");
    RestoredRun r = restore(spec, job.start);
    const json patch = plan::vibration_patch(spec, job.amplitude, job.t_prime, job.twin);
    apply_drive_patch(r.sim, patch, "vibration patch");
    r.scene["drive_patches"].push_back({{"time", r.sim.time()}, {"patch", patch}});
    req.steps = steps_until(r.sim, until.value_or(plan::run_end(spec, job.t_prime)));
    const Provenance prov = current_provenance(r.scene, job.run);
    const RunSummary s = execute_run(r.sim, r.scene, prov, req);
    emit(result_of(event, r.sim, s, prov));
}

void run(const campaign::Spec& spec, const PerturbedJob& job, const json& event, const Emit& emit) {
    run_perturbed(spec, job, std::nullopt, event, emit);
}

void run(const campaign::Spec& spec, const ClockAdvanceJob& job, const json& event,
         const Emit& emit) {
    run_perturbed(spec, job.perturbed, job.until, event, emit);
}

void run_job(const campaign::Spec& spec, const json& event, const Emit& emit) {
    std::visit([&](const auto& job) { run(spec, job, event, emit); }, job_from_json(event));
}

}  // namespace

void execute_job(const campaign::Spec& spec, const json& job, int threads, const Emit& emit) {
    if (threads > 0) omp_set_num_threads(threads);
    auto fail = [&](const std::string& what, bool transient) {
        json e = job;
        e["event"] = "failed";
        e["error"] = what;
        e["transient"] = transient;
        emit(e);
    };
    try {
        run_job(spec, job, emit);
    } catch (const Interrupted& e) {  // a stop signal: the run goes back to pending
        json ev = job;
        ev["event"] = "interrupted";
        ev["error"] = e.what();
        emit(ev);
    } catch (const ConfigError& e) {
        fail(e.what(), false);
    } catch (const NumericalError& e) {
        fail(e.what(), false);
    } catch (const IoError& e) {
        fail(e.what(), true);
    } catch (const std::exception& e) {
        fail(e.what(), true);
    }
}

}  // namespace gouge::farm
