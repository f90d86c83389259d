#include "farm/executor.hpp"

#include "core/errors.hpp"
#include "core/stop.hpp"
#include "engine/runner.hpp"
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

// The reference's state at the start of shear: the consolidated state with the shear patch.
RestoredRun shear_start(const campaign::Spec& spec, const json& job) {
    RestoredRun r = restore(spec, job.at("start").get<std::string>());
    apply_drive_patch(r.sim, plan::shear_patch(spec, job.at("pressure")), "shear patch");
    r.sim.sample_every = spec.shear.sample_every;
    return r;
}

void run_job(const campaign::Spec& spec, const json& job, const Emit& emit) {
    const std::string kind = job.at("kind");
    const std::string out = job.at("out");
    fs::create_directories(fs::path(out).parent_path());
    RunRequest req;
    req.out = out;
    req.progress_seconds = 0;
    req.label = kind;
    std::int64_t first_step = 0, total = 1;
    if (kind == "consolidate") {
        const json scene = plan::consolidation_scene(spec, job.at("pressure"));
        LoadedScene loaded = load_scene(scene, spec.file, spec.scene_folder);
        (void)check_time_step(loaded.sim, loaded.dt_safety, spec.file);  // warned by the preflight
        apply_speed_settings(spec, loaded.sim);
        loaded.sim.prepare();
        req.steps = loaded.steps;
        req.settle = loaded.settle;
        const Provenance prov = current_provenance(loaded.scene, job.at("run"));
        const RunSummary s = execute_run(loaded.sim, loaded.scene, prov, req);
        emit(result_of(job, loaded.sim, s, prov));
        return;
    }
    if (kind == "reference") {
        const std::string resume = job.value("resume", "");
        RestoredRun r = resume.empty() ? shear_start(spec, job) : restore(spec, resume);
        first_step = r.sim.step;
        req.steps = steps_until(r.sim, job.at("until"));
        total = std::max<std::int64_t>(1, req.steps);
        req.checkpoint_every = spec.shear.checkpoint_every;
        for (const json& t : job.value("checkpoint_at", json::array()))
            req.checkpoint_at.push_back(t.get<double>());
        req.checkpoint_prefix = job.at("checkpoint_prefix");
        // Steps and wall seconds of this attempt so far: `campaign status` takes its rate from
        // the runs in flight (the rate of what runs now, not of the stages done before).
        const auto started = std::chrono::steady_clock::now();
        req.on_checkpoint = [&](const std::string& path, std::int64_t step) {
            const std::chrono::duration<double> elapsed =
                std::chrono::steady_clock::now() - started;
            emit({{"event", "progress"},
                  {"job", job},
                  {"checkpoint", path},
                  {"progress", static_cast<double>(step - first_step) / total},
                  {"steps", step - first_step},
                  {"seconds", elapsed.count()},
                  {"particles", r.sim.p.size()}});
        };
        const Provenance prov = current_provenance(r.scene, job.at("run"));
        const RunSummary s = execute_run(r.sim, r.scene, prov, req);
        emit(result_of(job, r.sim, s, prov));
        return;
    }
    if (kind == "fork") {
        // Start from the latest reference checkpoint at or before the fork time (or from the
        // start of shear), and advance to the fork time: bit for bit the reference's state there.
        const double fork_time = job.at("fork_time");
        std::string best;
        double best_time = -1;
        for (const json& c : job.value("checkpoints", json::array())) {
            const std::string path = c.at("path");
            const double t = c.at("time");
            if (t <= fork_time + 1e-12 && t > best_time && fs::exists(path))
                best = path, best_time = t;
        }
        RestoredRun r = best.empty() ? shear_start(spec, job) : restore(spec, best);
        req.steps = steps_until(r.sim, fork_time);
        const Provenance prov = current_provenance(r.scene, job.at("reference"));
        const RunSummary s = execute_run(r.sim, r.scene, prov, req);
        emit(result_of(job, r.sim, s, prov));
        return;
    }
    if (kind == "perturbed") {
        RestoredRun r = restore(spec, job.at("start").get<std::string>());
        const double t_prime = job.at("t_prime");
        const json patch =
            plan::vibration_patch(spec, job.at("amplitude"), t_prime, job.value("twin", 0));
        apply_drive_patch(r.sim, patch, "vibration patch");
        r.scene["drive_patches"].push_back({{"time", r.sim.time()}, {"patch", patch}});
        // A clock-advance run goes on to the scheduler's `until` (past the reference's next slip).
        req.steps = steps_until(r.sim, job.value("until", plan::run_end(spec, t_prime)));
        const Provenance prov = current_provenance(r.scene, job.at("run"));
        const RunSummary s = execute_run(r.sim, r.scene, prov, req);
        emit(result_of(job, r.sim, s, prov));
        return;
    }
    throw ConfigError("unknown job kind '" + kind + "'");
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
