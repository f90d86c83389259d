// The rate behind `campaign status`'s ETA: the runs in flight once they have run long enough,
// else the runs done; and the store keeps a running attempt's steps and seconds for it.

#include "db/store.hpp"
#include "plan/remaining.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

using namespace gouge;
namespace fs = std::filesystem;

namespace {

db::RunRow row(const std::string& state, double seconds, std::int64_t steps,
               std::int64_t particles) {
    db::RunRow r;
    r.id = state + std::to_string(seconds);
    r.state = state;
    r.seconds = seconds;
    r.steps = steps;
    r.particles = particles;
    return r;
}

TEST(MeasuredRate, TheRunsInFlightSetTheRateOnceTheyHaveRunLongEnough) {
    // A slow damped consolidation done; two shears in flight, three times faster.
    const std::vector<db::RunRow> runs = {row("done", 1000, 900000, 6000),
                                          row("running", 20, 55000, 6000),
                                          row("running", 20, 53000, 6000), row("pending", 0, 0, 0)};
    const plan::MeasuredRate now = plan::measured_rate(runs, true);
    EXPECT_TRUE(now.from_running);
    EXPECT_DOUBLE_EQ(now.steps_per_second, 108000.0 / 40);
    EXPECT_EQ(now.particles, 6000);

    // Not in flight (no campaign holds the folder): the rows say 'running' but nothing runs.
    const plan::MeasuredRate done = plan::measured_rate(runs, false);
    EXPECT_FALSE(done.from_running);
    EXPECT_DOUBLE_EQ(done.steps_per_second, 900.0);

    // Too little measured in flight yet: the runs done.
    EXPECT_FALSE(plan::measured_rate(runs, true, 60).from_running);
}

TEST(MeasuredRate, NothingMeasuredGivesZero) {
    const std::vector<db::RunRow> runs = {row("running", 0, 0, 0), row("pending", 0, 0, 0),
                                          row("failed", 10, 1000, 6000)};
    EXPECT_EQ(plan::measured_rate(runs, true).steps_per_second, 0);
    EXPECT_EQ(plan::measured_rate({}, true).steps_per_second, 0);
}

TEST(Store, ARunningAttemptKeepsItsStepsAndSecondsAndANewAttemptStartsFromZero) {
    const fs::path dir = fs::temp_directory_path() / ("gouge_progress_" + std::to_string(getpid()));
    fs::create_directories(dir);
    {
        db::Store store((dir / "campaign.db").string());
        const int campaign = store.ensure_campaign("c", "c.json", "h", "{}");
        db::RunRow r;
        r.id = "abc";
        r.kind = "reference";
        r.pressure_mpa = 40;
        r.params_json = "{}";
        store.add_run(campaign, r);
        store.mark_running("abc");
        store.set_progress("abc", {0.25, 12.5, 33333, 5989}, "runs/abc/cp_000000033333.h5");
        db::RunRow got = *store.run("abc");
        EXPECT_EQ(got.state, "running");
        EXPECT_DOUBLE_EQ(got.progress, 0.25);
        EXPECT_DOUBLE_EQ(got.seconds, 12.5);
        EXPECT_EQ(got.steps, 33333);
        EXPECT_EQ(got.particles, 5989);
        EXPECT_EQ(got.checkpoint, "runs/abc/cp_000000033333.h5");

        store.mark_running("abc");  // resumed: a new attempt
        got = *store.run("abc");
        EXPECT_EQ(got.seconds, 0);
        EXPECT_EQ(got.steps, 0);
        EXPECT_EQ(got.checkpoint, "runs/abc/cp_000000033333.h5");  // where it resumes from
    }
    fs::remove_all(dir);
}

}  // namespace
