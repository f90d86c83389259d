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

// What every job's run needs besides its own fields.
struct Context {
    const campaign::Spec& spec;
    const json& event;
    const Emit& emit;
    Placement& placement;
    bool placed = false;  // placement.place was called (it may have thrown)
};

json result_of(const json& job, const Simulation& sim, const RunSummary& s,
               const Provenance& prov) {
    json r = job;
    r["event"] = "done";
    r["seconds"] = s.seconds;
    r["steps"] = s.steps;
    r["particles"] = sim.whole_particles().size();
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

// Places the prepared run, executes it and emits its result.
void execute_placed(Context& c, Simulation& sim, const json& scene, const Provenance& prov,
                    const RunRequest& req) {
    c.placed = true;
    c.placement.place(sim);
    const RunSummary s = execute_run(sim, scene, prov, req);
    c.emit(result_of(c.event, sim, s, prov));
}

void run(Context& c, const ConsolidateJob& job) {
    RunRequest req = request_for(job.out, "consolidate");
    const json scene = plan::consolidation_scene(c.spec, job.pressure_mpa);
    LoadedScene loaded = load_scene(scene, c.spec.file, c.spec.scene_folder);
    (void)check_time_step(loaded.sim, loaded.dt_safety, c.spec.file);  // warned by the preflight
    apply_speed_settings(c.spec, loaded.sim);
    loaded.sim.prepare();
    req.steps = loaded.steps;
    req.settle = loaded.settle;
    execute_placed(c, loaded.sim, loaded.scene, current_provenance(loaded.scene, job.run), req);
}

void run(Context& c, const ReferenceJob& job) {
    RunRequest req = request_for(job.out, "reference");
    plan::ShearCell cell = plan::shear_cell(c.spec, job.pressure_mpa, c.spec.shear.velocity);
    if (job.velocity > 0) cell.velocity = job.velocity;
    if (job.servo_gain > 0) cell.servo_gain = job.servo_gain;
    RestoredRun r =
        job.resume.empty() ? shear_start(c.spec, job.start, cell) : restore(c.spec, job.resume);
    const std::int64_t first_step = r.sim.step;
    req.steps = steps_until(r.sim, job.until);
    const std::int64_t total = std::max<std::int64_t>(1, req.steps);
    req.checkpoint_every = c.spec.shear.checkpoint_every;
    req.checkpoint_at = job.checkpoint_at;
    req.checkpoint_prefix = job.checkpoint_prefix;
    // Steps and wall seconds of this attempt so far: `campaign status` takes its rate from
    // the runs in flight (the rate of what runs now, not of the stages done before).
    const auto started = std::chrono::steady_clock::now();
    req.on_checkpoint = [&](const std::string& path, std::int64_t step) {
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - started;
        c.emit({{"event", "progress"},
                {"job", c.event},
                {"checkpoint", path},
                {"progress", static_cast<double>(step - first_step) / total},
                {"steps", step - first_step},
                {"seconds", elapsed.count()},
                {"particles", r.sim.whole_particles().size()}});
    };
    execute_placed(c, r.sim, r.scene, current_provenance(r.scene, job.run), req);
}

// Starts from the latest reference checkpoint at or before the fork time (or from the start of
// shear), and advances to the fork time: bit for bit the reference's state there.
void run(Context& c, const ForkPointJob& job) {
    RunRequest req = request_for(job.out, "fork");
    std::string best;
    double best_time = -1;
    for (const ReferenceCheckpoint& cp : job.checkpoints)
        if (cp.time <= job.fork_time + 1e-12 && cp.time > best_time && fs::exists(cp.path))
            best = cp.path, best_time = cp.time;
    RestoredRun r =
        best.empty()
            ? shear_start(c.spec, job.start,
                          plan::shear_cell(c.spec, job.pressure_mpa, c.spec.shear.velocity))
            : restore(c.spec, best);
    req.steps = steps_until(r.sim, job.fork_time);
    execute_placed(c, r.sim, r.scene, current_provenance(r.scene, job.reference), req);
}

// A perturbed run ends at the window's end plus the extension; a clock-advance run goes on to
// the scheduler's `until` (past the reference's next slip).
void run_perturbed(Context& c, const PerturbedJob& job, std::optional<double> until) {
    RunRequest req = request_for(job.out, "perturbed");
    RestoredRun r = restore(c.spec, job.start);
    const json patch = plan::vibration_patch(c.spec, job.amplitude, job.t_prime, job.twin);
    apply_drive_patch(r.sim, patch, "vibration patch");
    r.scene["drive_patches"].push_back({{"time", r.sim.time()}, {"patch", patch}});
    req.steps = steps_until(r.sim, until.value_or(plan::run_end(c.spec, job.t_prime)));
    execute_placed(c, r.sim, r.scene, current_provenance(r.scene, job.run), req);
}

void run(Context& c, const PerturbedJob& job) {
    run_perturbed(c, job, std::nullopt);
}

void run(Context& c, const ClockAdvanceJob& job) {
    run_perturbed(c, job.perturbed, job.until);
}

class WholeRunHere final : public Placement {
public:
    void place(Simulation&) override {}
    void failed_before_placing(const std::string&) override {}
};

}  // namespace

Placement& whole_run_here() {
    static WholeRunHere here;
    return here;
}

void execute_job(const campaign::Spec& spec, const json& job, int threads, const Emit& emit,
                 Placement& placement) {
    if (threads > 0) omp_set_num_threads(threads);
    Context c{spec, job, emit, placement};
    auto fail = [&](const std::string& what, bool transient) {
        if (!c.placed) placement.failed_before_placing(what);
        json e = job;
        e["event"] = "failed";
        e["error"] = what;
        e["transient"] = transient;
        emit(e);
    };
    try {
        std::visit([&](const auto& j) { run(c, j); }, job_from_json(job));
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
