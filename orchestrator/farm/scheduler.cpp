#include "farm/scheduler.hpp"

#include "core/stop.hpp"
#include "farm/jobs.hpp"
#include "farm/stages.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace gouge::farm {

using nlohmann::json;

namespace {

// Submits `jobs` in order while the farm has a free slot; false once it has none.
bool submit(Study& study, Farm& farm, const std::vector<Job>& jobs) {
    for (const Job& job : jobs) {
        if (static_cast<int>(study.in_flight.size()) >= farm.slots()) return false;
        const std::string key = job_key(job);
        json j = to_json(job);
        j["key"] = key;
        farm.submit(j);
        study.in_flight.insert(key);
        if (const auto run = job_run(job)) study.store.mark_running(*run);
        study.log << "[info] start " << key << "\n";
    }
    return static_cast<int>(study.in_flight.size()) < farm.slots();
}

void record_progress(Study& study, const json& e) {
    if (!e.contains("job") || !e["job"].contains("run")) return;
    study.store.set_progress(
        e["job"]["run"],
        {e.value("progress", 0.0), e.value("seconds", 0.0), e.value("steps", std::int64_t{0}),
         e.value("particles", std::int64_t{0})},
        e.contains("checkpoint") ? study.layout.relative(e["checkpoint"]) : "");
}

// A fork point given up: its perturbed runs cannot start, so they fail with its error (a resume
// makes them pending again, and the fork point is tried anew).
void give_up_fork_point(Study& study, const ForkPointJob& fork, const std::string& key,
                        const std::string& error) {
    study.fork_failed.insert(key);
    for (const db::RunRow* r : study.perturbed_runs(fork.reference, fork.index))
        if (r->state == "pending")
            study.store.mark_failed(r->id, "fork point " + key + " failed: " + error, false);
    study.refresh();
}

void record_failure(Study& study, const Job& job, const std::string& key, const json& e) {
    const bool transient = e.value("transient", false);
    study.log << "[error] " << key << " failed: " << e.value("error", "") << "\n";
    if (const auto* fork = std::get_if<ForkPointJob>(&job)) {
        if (!transient || ++study.fork_attempts[key] >= 2)
            give_up_fork_point(study, *fork, key, e.value("error", ""));
        return;
    }
    const std::string run = *job_run(job);
    const auto row = study.store.run(run);
    study.store.mark_failed(run, e.value("error", ""), transient && row && row->attempts < 2);
    study.refresh();
}

void record_done(Study& study, const Job& job, const std::string& key, const json& e) {
    if (const auto* fork = std::get_if<ForkPointJob>(&job)) {
        study.store.set_fork_point(fork_point_of(study, *fork));
        study.log << "[info] done " << key << "\n";
        return;
    }
    std::optional<db::Measures> m;
    if (const auto* p = std::get_if<PerturbedJob>(&job)) m = measure_perturbed(study, *p, false);
    if (const auto* c = std::get_if<ClockAdvanceJob>(&job))
        m = measure_perturbed(study, c->perturbed, true);
    std::optional<db::Regime> regime;
    if (const auto* r = std::get_if<ReferenceJob>(&job))
        if (const PressureStages* ps = study.pressure_of_reference(r->run))
            regime = regime_of_finished(study, *ps, e.at("out"));
    json provenance = e.value("provenance", json::object());
    provenance["time_end"] = e.value("time_end", NAN);
    study.store.mark_done(*job_run(job), study.layout.relative(e.at("out")),
                          e.value("seconds", 0.0), e.value("steps", 0), e.value("particles", 0),
                          provenance, m, regime);
    study.log << "[info] done " << key << " (" << e.value("seconds", 0.0) << " s)";
    if (m)
        study.log << " friction drop " << m->friction_drop << ", energy release "
                  << m->energy_release;
    if (regime)
        study.log << " " << regime->regime_class << (regime->borderline ? " (borderline)" : "")
                  << ", " << regime->slips << " slips";
    study.log << "\n";
    study.refresh();
}

// One line of runs done / running / failed, at most every second on a terminal (10 s else).
class ProgressLine {
public:
    explicit ProgressLine(const Study& study) : study_(study) {}
    void print(bool force);

private:
    using clock = std::chrono::steady_clock;
    const Study& study_;
    const clock::time_point start_ = clock::now();
    clock::time_point last_ = start_ - std::chrono::seconds(60);
    const bool tty_ = isatty(STDERR_FILENO) != 0;
};

void ProgressLine::print(bool force) {
    const auto now = clock::now();
    if (!force && now - last_ < std::chrono::seconds(tty_ ? 1 : 10)) return;
    last_ = now;
    int done = 0, failed = 0;
    for (const auto& [id, r] : study_.rows)
        done += r.state == "done", failed += r.state == "failed";
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    char line[256];
    std::snprintf(line, sizeof line, "[progress] %d/%d runs done, %d running, %d failed, %.0f s",
                  done, static_cast<int>(study_.rows.size()),
                  static_cast<int>(study_.in_flight.size()), failed, elapsed);
    study_.log << line << "\n";
    study_.log.flush();
}

}  // namespace

void submit_ready_jobs(Study& study, Farm& farm) {
    for (PressureStages& ps : study.pressures) {
        if (!submit(study, farm, consolidation_jobs(study, ps))) return;
        if (!study.done(ps.consolidate)) continue;
        if (!submit(study, farm, reference_jobs(study, ps))) return;
        settle_vibration_times(study, ps);
        if (!submit(study, farm, fork_point_jobs(study, ps))) return;
        if (!submit(study, farm, perturbed_jobs(study, ps))) return;
    }
}

void record_event(Study& study, const json& e) {
    const std::string event = e.value("event", "");
    if (event == "progress") return record_progress(study, e);
    const std::string key = e.value("key", "");
    study.in_flight.erase(key);
    const Job job = job_from_json(e);
    if (event == "interrupted") {
        // A worker stopped by its own signal stops the campaign too (else its job would be
        // started again at once).
        if (!stop_requested()) request_stop(SIGTERM);
        study.log << "[info] " << key << " stopped: " << e.value("error", "") << "\n";
        if (const auto run = job_run(job)) study.store.mark_pending(*run);
        study.refresh();
    } else if (event == "failed") {
        record_failure(study, job, key, e);
    } else {
        record_done(study, job, key, e);
    }
}

namespace {

// After an error in the scheduler: asks the jobs in flight to stop and waits for them (recording
// how each ended: back to pending if stopped), so the error reaches the caller now, not when the
// longest run ends. A run whose end cannot be recorded stays `running` (a resume restarts it).
void stop_in_flight(Study& study, Farm& farm) {
    if (!stop_requested()) request_stop(SIGTERM);
    farm.interrupt();
    while (!study.in_flight.empty())
        for (const json& e : farm.events(1.0)) {
            if (e.value("event", "") == "progress") continue;
            try {
                record_event(study, e);
            } catch (const std::exception& again) {
                study.in_flight.erase(e.value("key", ""));
                study.log << "[error] " << again.what() << "\n";
            }
        }
}

void schedule(Study& study, Farm& farm, ProgressLine& progress) {
    bool interrupted = false;
    while (true) {
        if (!stop_requested()) {
            submit_ready_jobs(study, farm);
        } else if (!interrupted) {  // a stop signal: the runs in flight stop between steps
            interrupted = true;
            study.log << "[info] stopping: " << study.in_flight.size() << " run(s) in flight\n";
            farm.interrupt();
        }
        if (study.in_flight.empty()) break;
        for (const json& e : farm.events(1.0)) record_event(study, e);
        progress.print(false);
    }
}

}  // namespace

CampaignTotals run_campaign(const campaign::Spec& spec, const plan::Layout& layout,
                            db::Store& store, Farm& farm, std::ostream& log) {
    Study study(spec, layout, store, log);
    record_missing_regimes(study);
    ProgressLine progress(study);
    try {
        schedule(study, farm, progress);
    } catch (const std::exception& e) {
        log << "[error] " << e.what() << "; stopping the " << study.in_flight.size()
            << " run(s) in flight\n";
        stop_in_flight(study, farm);
        throw;
    }
    study.refresh();
    progress.print(true);
    return tally(study);
}

}  // namespace gouge::farm
