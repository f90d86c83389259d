// The scheduler's stages one by one (farm/stages.hpp) on the smoke campaign's plan, in a store of
// their own, without running the solver: what each finds ready and the jobs it builds. And the
// typed jobs: each survives its trip through JSON (how it crosses to an MPI worker).

#include "campaign/spec.hpp"
#include "core/errors.hpp"
#include "core/stop.hpp"
#include "db/store.hpp"
#include "farm/jobs.hpp"
#include "farm/scheduler.hpp"
#include "farm/stages.hpp"
#include "farm/study.hpp"
#include "io/run_file.hpp"
#include "observe/observables.hpp"
#include "plan/plan.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace gouge;
namespace fs = std::filesystem;

namespace {

const std::string smoke = std::string(GOUGE_SOURCE_DIR) + "/campaigns/smoke.json";

// The smoke campaign planned into a fresh folder; its consolidation ends at `shear_start`.
class Stages : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() /
              ("gouge_stages_" + std::to_string(getpid()) + "_" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
        spec = campaign::read_spec(smoke);
        layout = plan::Layout{dir.string()};
        store = std::make_unique<db::Store>(layout.db());
        const int id = store->ensure_campaign("smoke", smoke, "h", "{}");
        for (const auto& row : plan::plan_runs(spec)) store->add_run(id, row);
        study = std::make_unique<farm::Study>(spec, layout, *store, log);
    }
    void TearDown() override {
        study.reset();
        store.reset();
        fs::remove_all(dir);
    }
    farm::PressureStages& pressure() { return study->pressures.at(0); }
    void finish(const std::string& id, double time_end) {
        store->mark_done(id, layout.relative(layout.run_file(id)), 1.0, 10, 100,
                         {{"time_end", time_end}}, std::nullopt);
        study->refresh();
    }
    // A reference checkpoint at time t (its name) whose series has samples at `samples` (default:
    // one at t), each with mu = 10 t and shear stress = 100 t; a tiny packing as its state.
    void checkpoint_at(double t, std::vector<double> samples = {}) {
        if (samples.empty()) samples = {t};
        fs::create_directories(layout.run_dir(pressure().reference));
        char name[32];
        std::snprintf(name, sizeof name, "/cp_%012lld.h5",
                      static_cast<long long>(std::llround(t / plan::time_step(spec))));
        Simulation sim = test::sheared_packing(4, 2);
        sim.prepare();
        sim.series = Series(observable_names());
        const auto column = [&](const std::string& n) {
            return std::find(sim.series.names.begin(), sim.series.names.end(), n) -
                   sim.series.names.begin();
        };
        for (double time : samples) {
            std::vector<double> row(sim.series.names.size(), 0.0);
            row[column("time")] = time;
            row[column("mu")] = 10 * time;
            row[column("shear_stress")] = 100 * time;
            sim.series.append(row);
        }
        write_run_file(layout.run_dir(pressure().reference) + name, sim, nlohmann::json::object(),
                       current_provenance({}));
    }
    fs::path dir;
    campaign::Spec spec;
    plan::Layout layout;
    std::unique_ptr<db::Store> store;
    std::ostringstream log;
    std::unique_ptr<farm::Study> study;
    static constexpr double shear_start = 1.25;
};

TEST_F(Stages, AConsolidationIsOneJobUntilItIsInFlight) {
    const auto jobs = farm::consolidation_jobs(*study, pressure());
    ASSERT_EQ(jobs.size(), 1u);
    const auto& job = std::get<farm::ConsolidateJob>(jobs[0]);
    EXPECT_EQ(job.run, pressure().consolidate);
    EXPECT_EQ(job.pressure_mpa, 40.0);
    EXPECT_EQ(job.out, layout.run_file(job.run));
    study->in_flight.insert(job.run);
    EXPECT_TRUE(farm::consolidation_jobs(*study, pressure()).empty());
}

TEST_F(Stages, TheReferenceWaitsForItsConsolidationAndShearsForTheDuration) {
    EXPECT_TRUE(farm::reference_jobs(*study, pressure()).empty());
    finish(pressure().consolidate, shear_start);
    const auto jobs = farm::reference_jobs(*study, pressure());
    ASSERT_EQ(jobs.size(), 1u);
    const auto& job = std::get<farm::ReferenceJob>(jobs[0]);
    EXPECT_EQ(job.run, pressure().reference);
    EXPECT_DOUBLE_EQ(job.until, shear_start + spec.shear.duration);
    EXPECT_EQ(job.resume, "");
    EXPECT_EQ(job.start, layout.absolute(study->row(pressure().consolidate).output));
    EXPECT_EQ(job.checkpoint_prefix, layout.checkpoint_prefix(job.run));
}

TEST_F(Stages, ListedTimesAreKnownOnceConsolidatedAndRecordedOnThePerturbedRuns) {
    farm::settle_vibration_times(*study, pressure());
    EXPECT_FALSE(pressure().times_known);
    finish(pressure().consolidate, shear_start);
    farm::settle_vibration_times(*study, pressure());
    ASSERT_TRUE(pressure().times_known);
    ASSERT_EQ(pressure().t_prime.size(), 2u);
    EXPECT_DOUBLE_EQ(pressure().t_prime[0], shear_start + 0.35);
    EXPECT_DOUBLE_EQ(pressure().t_prime[1], shear_start + 0.5);
    for (const auto& [id, r] : study->rows)
        if (r.kind == "perturbed") {
            ASSERT_TRUE(r.t_prime);
            EXPECT_DOUBLE_EQ(*r.t_prime, pressure().t_prime.at(*r.vibration_index));
        }
}

TEST_F(Stages, AForkPointStartsOnceTheRunningReferenceHasACheckpointPastItsTime) {
    finish(pressure().consolidate, shear_start);
    farm::settle_vibration_times(*study, pressure());
    store->mark_running(pressure().reference);
    study->refresh();
    EXPECT_TRUE(farm::fork_point_jobs(*study, pressure()).empty());
    checkpoint_at(shear_start + 0.2);  // before both times
    EXPECT_TRUE(farm::fork_point_jobs(*study, pressure()).empty());
    checkpoint_at(shear_start + 0.4);  // past the first
    auto jobs = farm::fork_point_jobs(*study, pressure());
    ASSERT_EQ(jobs.size(), 1u);
    const auto& fork = std::get<farm::ForkPointJob>(jobs[0]);
    EXPECT_EQ(fork.index, 0);
    EXPECT_DOUBLE_EQ(fork.t_prime, shear_start + 0.35);
    EXPECT_DOUBLE_EQ(fork.fork_time, shear_start + 0.35 - spec.vibration.fork_lead);
    EXPECT_EQ(fork.checkpoints.size(), 2u);
    EXPECT_EQ(farm::job_key(jobs[0]), "fork:" + pressure().reference.substr(0, 16) + ":0");
    study->in_flight.insert(farm::job_key(jobs[0]));
    EXPECT_TRUE(farm::fork_point_jobs(*study, pressure()).empty());
    finish(pressure().reference, shear_start + spec.shear.duration);  // done: every time
    EXPECT_EQ(farm::fork_point_jobs(*study, pressure()).size(), 1u);
}

TEST_F(Stages, TheControlRunsFirstAndTheOthersOnceItIsDone) {
    finish(pressure().consolidate, shear_start);
    farm::settle_vibration_times(*study, pressure());
    EXPECT_TRUE(farm::perturbed_jobs(*study, pressure()).empty());  // no fork point yet
    const std::string fork = layout.fork_file(pressure().reference, 0);
    fs::create_directories(fs::path(fork).parent_path());
    std::ofstream(fork) << "";
    store->set_fork_point({pressure().reference, 0, pressure().t_prime[0],
                           pressure().t_prime[0] - 0.1, 0.5, 3.0, layout.relative(fork)});
    auto jobs = farm::perturbed_jobs(*study, pressure());
    ASSERT_EQ(jobs.size(), 1u);
    const auto& control = std::get<farm::PerturbedJob>(jobs[0]);
    EXPECT_EQ(control.amplitude, 0.0);
    EXPECT_EQ(control.twin, 0);
    EXPECT_EQ(control.start, fork);
    finish(control.run, pressure().t_prime[0] + 0.3);
    jobs = farm::perturbed_jobs(*study, pressure());
    ASSERT_EQ(jobs.size(), 3u);  // two amplitudes and the twin, all at the first time
    for (const auto& job : jobs) EXPECT_EQ(std::get<farm::PerturbedJob>(job).index, 0);
}

TEST_F(Stages, TheSchedulerFillsTheFarmsSlotsInTheOrderOfTheStageGraph) {
    struct FakeFarm : farm::Farm {
        std::vector<nlohmann::json> submitted;
        int slots() const override { return 2; }
        int busy() const override { return static_cast<int>(submitted.size()); }
        void submit(const nlohmann::json& job) override { submitted.push_back(job); }
        std::vector<nlohmann::json> events(double) override { return {}; }
        void shutdown() override {}
        std::string describe() const override { return "fake"; }
    } farm;
    farm::submit_ready_jobs(*study, farm);
    ASSERT_EQ(farm.submitted.size(), 1u);  // the consolidation only
    EXPECT_EQ(farm.submitted[0]["kind"], "consolidate");
    EXPECT_EQ(store->run(pressure().consolidate)->state, "running");
    nlohmann::json done = farm.submitted[0];
    done["event"] = "done";
    done["time_end"] = shear_start;
    farm::record_event(*study, done);
    EXPECT_TRUE(study->in_flight.empty());
    farm::submit_ready_jobs(*study, farm);
    ASSERT_EQ(farm.submitted.size(), 2u);
    EXPECT_EQ(farm.submitted[1]["kind"], "reference");
    const farm::CampaignTotals totals = farm::tally(*study);
    EXPECT_EQ(totals.done, 1);
    EXPECT_EQ(totals.not_run, static_cast<int>(study->rows.size()) - 1);
}

// A checkpoint is written up to sample_every - 1 steps after its last sample: one past t' whose
// last sample is before t' does not make the fork point (its mu would be read from a run file
// the running reference has not written).
TEST_F(Stages, AForkPointWaitsForACheckpointWithASampleAtOrPastItsTime) {
    finish(pressure().consolidate, shear_start);
    farm::settle_vibration_times(*study, pressure());
    store->mark_running(pressure().reference);
    study->refresh();
    const double t = pressure().t_prime[0];
    checkpoint_at(t + 0.01, {t - 0.08, t - 0.02});  // after t', its last sample before
    EXPECT_FALSE(farm::reference_reached(*study, pressure(), t));
    EXPECT_TRUE(farm::fork_point_jobs(*study, pressure()).empty());
    EXPECT_THROW(farm::reference_series_past(*study, pressure().reference, t), std::runtime_error);
    checkpoint_at(t + 0.04, {t - 0.08, t - 0.02, t + 0.04});  // a sample past t'
    EXPECT_TRUE(farm::reference_reached(*study, pressure(), t));
    const auto jobs = farm::fork_point_jobs(*study, pressure());
    ASSERT_EQ(jobs.size(), 1u);
    const db::ForkPoint f = farm::fork_point_of(*study, std::get<farm::ForkPointJob>(jobs[0]));
    EXPECT_DOUBLE_EQ(f.mu, 10 * (t - 0.02));  // the sample nearest t'
    EXPECT_DOUBLE_EQ(f.shear_stress, 100 * (t - 0.02));
    const double dt = plan::time_step(spec);
    const double later = static_cast<double>(std::llround((t + 0.1) / dt)) * dt;
    checkpoint_at(later, {later});
    EXPECT_TRUE(farm::reference_reached(*study, pressure(), later + 1e-13));  // within 1e-12
    EXPECT_FALSE(farm::reference_reached(*study, pressure(), later + 1e-9));
}

// A fork point given up fails its perturbed runs with its error (so the store shows why they did
// not run); a resume makes them pending again.
TEST_F(Stages, AForkPointGivenUpFailsItsPerturbedRunsWithItsError) {
    finish(pressure().consolidate, shear_start);
    farm::settle_vibration_times(*study, pressure());
    farm::ForkPointJob fork;
    fork.reference = pressure().reference;
    fork.index = 0;
    nlohmann::json failed = farm::to_json(fork);
    failed["key"] = farm::job_key(fork);
    failed["event"] = "failed";
    failed["error"] = "cp.h5: checksum mismatch";
    failed["transient"] = true;
    farm::record_event(*study, failed);  // a transient error is tried once more
    for (const db::RunRow* r : study->perturbed_runs(fork.reference, 0))
        EXPECT_EQ(r->state, "pending");
    farm::record_event(*study, failed);
    const auto given_up = study->perturbed_runs(fork.reference, 0);
    ASSERT_FALSE(given_up.empty());
    for (const db::RunRow* r : given_up) {
        EXPECT_EQ(r->state, "failed");
        EXPECT_EQ(r->error,
                  "fork point " + farm::job_key(fork) + " failed: cp.h5: checksum mismatch");
    }
    for (const db::RunRow* r : study->perturbed_runs(fork.reference, 1))
        EXPECT_EQ(r->state, "pending");
    EXPECT_EQ(farm::tally(*study).failed, static_cast<int>(given_up.size()));
    EXPECT_EQ(store->retry_failed(), static_cast<int>(given_up.size()));  // what resume does
    study->refresh();
    for (const db::RunRow* r : study->perturbed_runs(fork.reference, 0))
        EXPECT_EQ(r->state, "pending");
}

// An error in the scheduler stops the jobs in flight and waits for them before it reaches the
// caller (else the caller would wait for the longest run to end), their runs back to pending.
TEST_F(Stages, AnErrorInTheSchedulerStopsTheJobsInFlightFirst) {
    struct FailingFarm : farm::Farm {
        std::vector<nlohmann::json> submitted;
        bool interrupted = false;
        int slots() const override { return 2; }
        int busy() const override { return static_cast<int>(submitted.size()); }
        void submit(const nlohmann::json& job) override { submitted.push_back(job); }
        std::vector<nlohmann::json> events(double) override {
            nlohmann::json e = submitted.back();
            if (e["kind"] == "consolidate") {
                e["event"] = "done";
                e["time_end"] = shear_start;
            } else if (interrupted) {
                e["event"] = "interrupted";
            } else {  // the reference runs; an event the scheduler cannot read
                return {{{"event", "done"}, {"key", "x"}, {"kind", "bake"}}};
            }
            return {e};
        }
        void interrupt() override { interrupted = true; }
        void shutdown() override {}
        std::string describe() const override { return "failing"; }
    } farm;
    EXPECT_THROW(farm::run_campaign(spec, layout, *store, farm, log), ConfigError);
    const bool stopped = stop_requested();
    request_stop(0);
    EXPECT_TRUE(stopped);
    EXPECT_TRUE(farm.interrupted);
    ASSERT_EQ(farm.submitted.size(), 2u);
    EXPECT_EQ(farm.submitted[1]["kind"], "reference");
    EXPECT_EQ(store->run(pressure().reference)->state, "pending");
    EXPECT_NE(log.str().find("stopping the 1 run(s) in flight"), std::string::npos) << log.str();
}

// "pick": "online" is read, gives its runs ids of their own (the default's stay), and anything
// else is refused naming its JSON pointer; the clock advance's times need the finished reference.
TEST(OnlinePicks, TheModeIsReadAndOnlyItsRunsGetOtherIds) {
    const fs::path dir = fs::temp_directory_path() / ("gouge_online_" + std::to_string(getpid()));
    fs::create_directories(dir);
    auto variant = [&](const std::string& name, nlohmann::json times) {
        times["times"] = nullptr;  // the base's listed times go (a JSON merge patch)
        const fs::path file = dir / name;
        std::ofstream(file) << nlohmann::json{{"base", smoke}, {"vibration_times", times}}.dump();
        return file.string();
    };
    const auto ids = [](const campaign::Spec& spec) {
        std::vector<std::string> out;
        for (const auto& r : plan::plan_runs(spec)) out.push_back(r.id);
        return out;
    };
    const campaign::Spec finished =
        campaign::read_spec(variant("finished.json", {{"count", 2}, {"after", 0.1}}));
    const campaign::Spec online = campaign::read_spec(
        variant("online.json", {{"count", 2}, {"after", 0.1}, {"pick", "online"}}));
    const campaign::Spec named = campaign::read_spec(
        variant("named.json", {{"count", 2}, {"after", 0.1}, {"pick", "finished"}}));
    EXPECT_FALSE(finished.times[0].online);
    EXPECT_TRUE(online.times[0].online);
    const auto a = ids(finished), b = ids(online);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a[0], b[0]);  // the consolidation and the reference are the same runs
    EXPECT_EQ(a[1], b[1]);
    for (size_t k = 2; k < a.size(); ++k) EXPECT_NE(a[k], b[k]);
    EXPECT_EQ(ids(named), a);
    try {
        campaign::read_spec(variant("bad.json", {{"count", 2}, {"after", 0.1}, {"pick", "soon"}}));
        ADD_FAILURE() << "\"pick\": \"soon\" was accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/vibration_times/pick"), std::string::npos)
            << e.what();
    }
    fs::remove_all(dir);
}

TEST(Jobs, EveryKindSurvivesItsTripThroughJson) {
    const farm::PerturbedJob p{"run3", 40, "fork.h5", 1e-4, 1, 2.5, 2, "p.h5"};
    const std::vector<farm::Job> jobs = {
        farm::ConsolidateJob{"run1", 4, "c.h5"},
        farm::ReferenceJob{"run2", 4, "c.h5", "cp.h5", 21.5, {1.0, 2.0}, "r.h5", "cp"},
        farm::ForkPointJob{"run2", 3, 4, "c.h5", {{"cp_1.h5", 1.0}}, 2.5, 2.4, "f.h5"},
        p,
        farm::ClockAdvanceJob{p, 3.2},
        farm::ClockAdvanceJob{p, std::nullopt}};
    for (const farm::Job& job : jobs) {  // every field differs from its default
        const nlohmann::json j = farm::to_json(job);
        EXPECT_TRUE(farm::job_from_json(j) == job) << j.dump();
    }
    EXPECT_EQ(farm::job_key(jobs[0]), "run1");
    EXPECT_FALSE(farm::job_run(jobs[2]));
    EXPECT_THROW(farm::job_from_json({{"kind", "bake"}}), ConfigError);
}

}  // namespace
