// `campaign` end to end on the smoke study: the table of friction drops, resume after kill -9,
// the MPI farm, bad campaign files, the folder lock. One uninterrupted run is shared by the tests.

#include "db/store.hpp"
#include "support/command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/file.h>
#include <thread>
#include <unistd.h>

using namespace gouge::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string bin = std::string(GOUGE_BINARY_DIR) + "/bin/campaign";
const std::string smoke = std::string(GOUGE_SOURCE_DIR) + "/campaigns/smoke.json";

// `campaign run` of the smoke study in DIR under mpirun (Debian's openmpi-bin: without it these
// tests fail, they never skip), with threads that wait passively as the ranks share the cores.
std::string smoke_under_mpirun(int ranks, const fs::path& dir, const std::string& options) {
    return "env OMP_WAIT_POLICY=passive ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root "
           "--oversubscribe -np " +
           std::to_string(ranks) + " " + bin + " run " + smoke + " --workdir " + dir.string() +
           " " + options;
}

json drops(const fs::path& dir) {
    const CommandResult r =
        run_command(bin + " query " + dir.string() + " friction-drops --format json");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return json::parse(r.out);
}

// The drop table without what names a run (a campaign file of another text has other run ids).
json measures_only(json table) {
    for (json& row : table)
        for (const char* key : {"run_id", "id", "run", "seconds"}) row.erase(key);
    return table;
}

// The smoke campaign with `patch` merged in, written to DIR/NAME (the scene by absolute path).
fs::path smoke_variant(const fs::path& dir, const std::string& name, const json& patch) {
    fs::create_directories(dir);
    json spec = json::parse(std::ifstream(smoke));
    spec["scene"] = std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json";
    spec.merge_patch(patch);
    const fs::path file = dir / name;
    std::ofstream(file) << spec.dump(1);
    return file;
}

class Campaign : public ::testing::Test {
protected:
    // ctest runs every test in its own process: the uninterrupted baseline lives in the build
    // folder, so later tests find it done and `campaign run` there is an instant resume.
    static void SetUpTestSuite() {
        // Keyed by the smoke campaign's and scene's text and by the build of the campaign binary:
        // an edited study or a rebuilt solver gets a fresh folder.
        std::stringstream text;
        text
            << std::ifstream(smoke).rdbuf()
            << std::ifstream(std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json").rdbuf()
            << fs::last_write_time(bin).time_since_epoch().count();
        root = new fs::path(fs::path(GOUGE_BINARY_DIR) / "test-campaigns" /
                            std::to_string(std::hash<std::string>{}(text.str())));
        fs::create_directories(*root);
        // Under `ctest -j` several test processes start here at once: one makes the baseline,
        // the others wait for it (and then resume a finished study) instead of finding the
        // folder busy.
        const int lock = ::open((*root / "baseline.lock").c_str(), O_CREAT | O_RDWR, 0644);
        ASSERT_GE(lock, 0);
        ASSERT_EQ(::flock(lock, LOCK_EX), 0);
        const CommandResult r =
            run_command(bin + " run " + smoke + " --workdir " + (*root / "reference").string() +
                        " --threads-per-run 1");
        ::close(lock);
        ASSERT_EQ(r.exit_code, 0) << r.out;
        baseline = new json(drops(*root / "reference"));
        baseline_cost = new std::string(cost_line(r.out));
    }
    // The "[info] cost: ..." line a campaign ends with.
    static std::string cost_line(const std::string& out) {
        const size_t at = out.find("[info] cost: ");
        return at == std::string::npos ? "" : out.substr(at, out.find('\n', at) - at);
    }
    static void TearDownTestSuite() {
        delete root;
        delete baseline;
        delete baseline_cost;
    }
    // `campaign resume DIR` finishes the study with the table of the undisturbed run, and counts
    // its cost as the undisturbed run's (a reference resumed from a checkpoint: its whole shear).
    static void resume_gives_the_baseline(const fs::path& dir) {
        const CommandResult r =
            run_command(bin + " resume " + dir.string() + " --threads-per-run 1");
        ASSERT_EQ(r.exit_code, 0) << r.out;
        EXPECT_EQ(drops(dir), *baseline);
        EXPECT_FALSE(baseline_cost->empty());
        EXPECT_EQ(cost_line(r.out), *baseline_cost);
    }
    static fs::path* root;
    static json* baseline;
    static std::string* baseline_cost;
};
fs::path* Campaign::root = nullptr;
json* Campaign::baseline = nullptr;
std::string* Campaign::baseline_cost = nullptr;

// --skin is a speed setting of the machine, not part of the study: the same folder identity
// and the same table bit for bit; a skin out of range is refused before anything runs.
TEST_F(Campaign, AnotherSkinGivesTheSameTableAndABadOneIsRefused) {
    const fs::path dir = *root / "skin";
    fs::remove_all(dir);
    const CommandResult r = run_command(bin + " run " + smoke + " --workdir " + dir.string() +
                                        " --threads-per-run 1 --skin 0.02");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(drops(dir), *baseline);
    for (const std::string bad : {"0", "-1", "nan", "11"}) {
        const CommandResult b = run_command(bin + " resume " + dir.string() + " --skin " + bad);
        EXPECT_EQ(b.exit_code, 2) << bad << ": " << b.out;
        EXPECT_NE(b.out.find("--skin"), std::string::npos) << b.out;
    }
}

TEST_F(Campaign, RecordsEveryVibrationTimeAndAmplitudeWithAnExactZeroControl) {
    const json& rows = *baseline;
    ASSERT_EQ(rows.size(), 8u);  // 2 vibration times x (control + 2 amplitudes + 1 twin)
    int twins = 0;
    for (const json& r : rows) {
        EXPECT_TRUE(r["shear_stress"].is_number());
        EXPECT_TRUE(r["friction_deficit"].is_number());  // every run has its extension
        EXPECT_TRUE(r["friction_drop_cycle"].is_number());
        if (r["twin"].is_number()) {  // nudged by 1e-12 L0: a different run, measured
            ++twins;
            EXPECT_EQ(r["amplitude"].get<double>(), 0.0);
            EXPECT_NE(r["friction_deficit"].get<double>(), 0.0);
            continue;
        }
        EXPECT_GE(r["friction_drop"].get<double>(), 0.0);
        if (r["amplitude"].get<double>() == 0.0) {
            EXPECT_EQ(r["friction_drop"].get<double>(), 0.0);  // exactly: a bit-exact fork
            EXPECT_EQ(r["energy_release"].get<double>(), 0.0);
            EXPECT_EQ(r["friction_deficit"].get<double>(), 0.0);
            EXPECT_EQ(r["friction_drop_cycle"].get<double>(), 0.0);
        }
    }
    EXPECT_EQ(twins, 2);
    // Larger vibration, larger drop, at both vibration times.
    for (int i = 0; i < 2; ++i) {
        double small = -1, large = -1;
        for (const json& r : rows) {
            if (r["vibration_index"] != i) continue;
            if (r["amplitude"] == 1e-5) small = r["friction_drop"];
            if (r["amplitude"] == 1e-4) large = r["friction_drop"];
        }
        EXPECT_GT(large, small) << "vibration " << i;
        EXPECT_GT(small, 0.0);
    }
}

TEST_F(Campaign, QueryFormatsParseAndTablesExist) {
    const std::string dir = (*root / "reference").string();
    const CommandResult csv = run_command(bin + " query " + dir + " friction-drops --format csv");
    ASSERT_EQ(csv.exit_code, 0);
    std::istringstream lines(csv.out);
    std::string header, line;
    std::getline(lines, header);
    EXPECT_EQ(header.rfind("pressure_mpa,vibration_index,t_prime,shear_stress", 0), 0u) << header;
    int n = 0;
    while (std::getline(lines, line)) {
        ++n;
        EXPECT_EQ(std::count(line.begin(), line.end(), ','),
                  std::count(header.begin(), header.end(), ','));
    }
    EXPECT_EQ(n, 8);
    EXPECT_EQ(
        json::parse(run_command(bin + " query " + dir + " energies --format json").out).size(), 8u);
    EXPECT_NE(run_command(bin + " query " + dir + " runs").out.find("(10 rows)"),
              std::string::npos);
    const CommandResult sql = run_command(
        bin + " query " + dir + " --sql 'SELECT count(*) AS n FROM measures' --format json");
    EXPECT_EQ(json::parse(sql.out)[0]["n"], 8);
    const CommandResult ro = run_command(bin + " query " + dir + " --sql 'DELETE FROM measures'");
    EXPECT_NE(ro.exit_code, 0) << "the query connection is read-only";
    EXPECT_EQ(drops(*root / "reference").size(), 8u);
    const CommandResult st = run_command(bin + " status " + dir);
    EXPECT_NE(st.out.find("perturbed: done=8"), std::string::npos) << st.out;
    EXPECT_EQ(run_command(bin + " query " + (*root / "nowhere").string()).exit_code, 2);
}

TEST_F(Campaign, CompareOfAStudyWithItselfGivesZeroDifferencesAndAMissingFolderIsBadInput) {
    const std::string dir = (*root / "reference").string();
    const CommandResult r = run_command(bin + " compare " + dir + " " + dir + " --format json");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const json rows = json::parse(r.out);
    EXPECT_GE(rows.size(), 2u * 9u);  // 2 amplitudes x 9 measures at 40 MPa
    for (const json& row : rows) EXPECT_EQ(row["difference"], 0.0) << row.dump();
    const CommandResult missing =
        run_command(bin + " compare " + dir + " " + (*root / "nowhere").string());
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.out.find("not a campaign folder"), std::string::npos) << missing.out;
}

// `campaign report FULL MODEL... --seeds S2 S3`: the fidelity chart. Two other packing seeds of
// the smoke study give the spread; a "model" that is the seed-2 folder itself must get exactly
// seed 2's error, the full model 0. Too few seeds or a missing folder: exit 2 before drawing.
TEST_F(Campaign, ReportOfSeveralFoldersDrawsTheFidelityChartAgainstTheSeedSpread) {
    const fs::path dir = *root / "fidelity";
    std::vector<std::string> seeds;
    for (int seed : {2, 3}) {
        json scene = json::parse(
            std::ifstream(std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json"));
        scene["particles"]["generate"]["seed"] = seed;
        const fs::path file =
            smoke_variant(dir, "seed" + std::to_string(seed) + ".json",
                          {{"name", "smoke_seed" + std::to_string(seed)}, {"scene", scene}});
        const fs::path work = dir / ("seed" + std::to_string(seed));
        const CommandResult r = run_command(bin + " run " + file.string() + " --workdir " +
                                            work.string() + " --threads-per-run 1");
        ASSERT_EQ(r.exit_code, 0) << r.out;
        seeds.push_back(work.string());
    }
    const std::string full = (*root / "reference").string();
    const fs::path out = dir / "chart";
    const CommandResult r = run_command(bin + " report " + full + " " + seeds[0] + " --seeds " +
                                        seeds[0] + " " + seeds[1] + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    for (const char* f :
         {"ladder.json", "ladder.md", "fig_error_vs_cost.png", "fig_error_vs_cost.svg"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    const json points = json::parse(std::ifstream(out / "ladder.json"))["points"];
    ASSERT_EQ(points.size(), 4u);
    EXPECT_EQ(points[0]["kind"], "full");
    EXPECT_EQ(points[0]["error"], 0.0);
    EXPECT_EQ(points[1]["kind"], "seed");
    EXPECT_EQ(points[3]["kind"], "rung");
    ASSERT_TRUE(points[1]["error"].is_number()) << points[1].dump();
    EXPECT_GT(points[1]["error"].get<double>(), 0.0);
    EXPECT_GT(points[1]["cells"].get<int>(), 0);
    EXPECT_EQ(points[3]["error"], points[1]["error"]);
    EXPECT_EQ(points[3]["particle_steps"], points[1]["particle_steps"]);
    EXPECT_GT(points[0]["particle_steps"].get<double>(), 0.0);

    const CommandResult one_seed =
        run_command(bin + " report " + full + " " + seeds[0] + " --seeds " + seeds[1]);
    EXPECT_EQ(one_seed.exit_code, 2);
    EXPECT_NE(one_seed.out.find("at least two"), std::string::npos) << one_seed.out;
    const CommandResult missing =
        run_command(bin + " report " + full + " " + (dir / "nowhere").string() + " --seeds " +
                    seeds[0] + " " + seeds[1]);
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.out.find("not a campaign folder"), std::string::npos) << missing.out;
}

TEST_F(Campaign, ThresholdsPerTimeAndOverTheMedianAgainstTheTwinFloor) {
    const CommandResult r =
        run_command(bin + " query " + (*root / "reference").string() + " thresholds --format json");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const json rows = json::parse(r.out);
    ASSERT_EQ(rows.size(), 6u);  // 2 measures x (2 vibration times + the median)
    int medians = 0;
    for (const json& t : rows) {
        EXPECT_EQ(t["pressure_mpa"], 40.0);
        EXPECT_EQ(t["twins"], 1);
        EXPECT_GT(t["noise_floor"].get<double>(), 0.0) << t;  // the twin differs
        EXPECT_EQ(t["paper_no_release_up_to"], 1e-6);
        if (t["vibration_index"].is_null()) ++medians;
        if (!t["threshold_amplitude"].is_null()) {
            EXPECT_TRUE(t["threshold_amplitude"] == 1e-5 || t["threshold_amplitude"] == 1e-4);
        }
    }
    EXPECT_EQ(medians, 2);
}

TEST_F(Campaign, ResumesAfterKillMinus9ToTheSameMeasures) {
    const fs::path dir = *root / "killed";
    fs::remove_all(dir);
    std::mt19937 rng(std::random_device{}());
    for (int round = 0; round < 2; ++round) {
        const int ms = std::uniform_int_distribution<int>(1500, 6000)(rng);
        const CommandResult r =
            run_command("timeout -s KILL " + std::to_string(ms / 1000.0) + " " + bin + " run " +
                        smoke + " --workdir " + dir.string() + " --threads-per-run 1");
        EXPECT_NE(r.exit_code, 2) << r.out;
    }
    const CommandResult st = run_command(bin + " status " + dir.string());
    if (st.out.find("perturbed: done=8") == std::string::npos) {  // killed before the end
        EXPECT_NE(st.out.find("not running: `campaign resume"), std::string::npos) << st.out;
        const bool measured = st.out.find("consolidate: done=1") != std::string::npos;
        EXPECT_NE(st.out.find(measured ? "(one per core)" : "once a run has made its first"),
                  std::string::npos)
            << st.out;
    }
    resume_gives_the_baseline(dir);
}

TEST_F(Campaign, MpiFarmGivesTheSameMeasuresAsOneJob) {
    const fs::path dir = *root / "mpi";
    fs::remove_all(dir);
    const CommandResult r = run_command(smoke_under_mpirun(2, dir, "--threads-per-run 1"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("1 MPI worker rank"), std::string::npos) << r.out;
    EXPECT_EQ(drops(dir), *baseline);
}

// --ranks-per-run 2 under mpirun -np 4: one group of two ranks, each of its runs spread over
// both, and the rank left over running alone. The table is the one-process table.
TEST_F(Campaign, MpiFarmWithRanksPerRunGivesTheOneProcessTable) {
    const fs::path dir = *root / "mpi_groups";
    fs::remove_all(dir);
    const CommandResult r =
        run_command(smoke_under_mpirun(4, dir, "--threads-per-run 1 --ranks-per-run 2"));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("1 group(s) of 2 MPI ranks, each run spread over its group, and 1 "
                         "rank(s) alone"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(drops(dir), *baseline);
}

// kill -9 of a rank that computes a run spread over its group: mpirun ends every rank, and a
// resume gives the undisturbed table.
TEST_F(Campaign, MpiFarmWithAKilledRankEndsMpirunAndAResumeFinishesIt) {
    const fs::path dir = *root / "mpi_killed";
    fs::remove_all(dir);
    const std::string kill_a_worker =  // a `campaign` process of this folder that is not rank 0
        "sleep 4; for p in $(pgrep -f -- '--workdir " + dir.string() +
        "'); do "
        "[ \"$(cat /proc/$p/comm)\" = campaign ] && [ \"$p\" != \"$(cat " +
        dir.string() + "/.lock)\" ] && kill -9 $p && break; done";
    const CommandResult r =
        run_command("(" + kill_a_worker + ") & timeout 120 " +
                    smoke_under_mpirun(4, dir, "--threads-per-run 1 --ranks-per-run 2") +
                    "; s=$?; wait; exit $s");
    if (r.exit_code == 0) GTEST_SKIP() << "the study finished before the kill";
    EXPECT_NE(r.exit_code, 124) << "mpirun hung after the kill: " << r.out;
    resume_gives_the_baseline(dir);
}

// Bad input: spreading runs without mpirun, over more ranks than mpirun gives the workers, or
// over more slabs than the layer holds, is one line and exit 2, said once; an error at the
// scheduler (a busy folder) ends every rank.
TEST_F(Campaign, RanksPerRunWithoutEnoughRanksIsOneLineOfBadInput) {
    CommandResult r = run_command(bin + " run " + smoke + " --workdir " +
                                  (*root / "unused").string() + " --ranks-per-run 2");
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("error: --ranks-per-run 2 spreads each run over MPI ranks: start the "
                         "campaign under mpirun -np 3 or more"),
              std::string::npos)
        << r.out;
    r = run_command(smoke_under_mpirun(2, *root / "unused", "--ranks-per-run 2"));
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("error: --ranks-per-run 2: mpirun -np 2 gives rank 0 to the scheduler "
                         "and 1 rank(s) to the runs"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("error:"), r.out.rfind("error:")) << r.out;
    // The smoke layer, 12 L0 long, takes at most 5 slabs one cutoff wide: refused before any run.
    r = run_command(smoke_under_mpirun(7, *root / "unused", "--ranks-per-run 6"));
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("--ranks-per-run 6: 6 ranks need slabs at least one halo wide"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("this layer takes at most 5 ranks"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("error:"), r.out.rfind("error:")) << r.out;
    EXPECT_FALSE(fs::exists(*root / "unused"));
}

TEST_F(Campaign, MpiFarmStopsEveryRankWhenTheSchedulerMeetsBadInput) {
    const fs::path dir = *root / "busy_mpi";
    fs::create_directories(dir);
    const int fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const CommandResult r =
        run_command("timeout 60 " + smoke_under_mpirun(3, dir, "--ranks-per-run 2"));
    ::close(fd);
    EXPECT_NE(r.exit_code, 124) << "the workers were left waiting: " << r.out;
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("is being run by another process"), std::string::npos) << r.out;
}

// Extra checkpoints for the forks' catch-up change where a fork starts, not what it computes
// (restarts are exact): the same measures. Once the times are picked, only the checkpoints a fork
// starts from, the regular ones and the latest stay.
TEST_F(Campaign, ForkCheckpointsGiveTheSameMeasuresAndOnlyTheNeededOnesStay) {
    const fs::path dir = *root / "fork_checkpoints";
    fs::remove_all(dir);
    const fs::path file =  // checkpoint_every is 0.2
        smoke_variant(dir, "smoke_dense.json", {{"shear", {{"fork_checkpoint_every", 0.05}}}});
    const CommandResult r = run_command(bin + " run " + file.string() + " --workdir " +
                                        (dir / "study").string() + " --threads-per-run 1");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("fork checkpoints no fork starts from"), std::string::npos) << r.out;
    EXPECT_EQ(measures_only(drops(dir / "study")), measures_only(*baseline));
    // Kept: 0.2 and 0.4 and 0.6 (regular), the latest, one per vibration time: at most 6 of 13.
    int kept = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir / "study" / "runs"))
        kept += e.path().filename().string().rfind("cp_", 0) == 0 && e.path().extension() == ".h5";
    EXPECT_GE(kept, 3);
    EXPECT_LE(kept, 6);
}

// A full disk, for real: a small tmpfs (needs root and a kernel that lets us mount; skipped
// otherwise). `dem run` and `campaign run` stop with exit 1 and the cause, leave no half-written
// file, record the failed run as failed; once there is room, a resume gives the undisturbed table.
TEST_F(Campaign, AFullDiskStopsCleanlyAndAResumeAfterFreeingSpaceGivesTheSameTable) {
    const fs::path mnt = *root / "full_disk";
    fs::create_directories(mnt);
    run_command("umount " + mnt.string());
    if (geteuid() != 0 ||
        run_command("mount -t tmpfs -o size=2000k tmpfs " + mnt.string()).exit_code != 0)
        GTEST_SKIP() << "cannot mount a small tmpfs here (needs root); full-disk test skipped";
    auto stray_tmp = [&] {
        int n = 0;
        for (const auto& e : fs::recursive_directory_iterator(mnt))
            n += e.path().extension() == ".tmp";
        return n;
    };
    const std::string dem = std::string(GOUGE_BINARY_DIR) + "/bin/dem";
    const std::string scene = std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json";
    run_command("mount -o remount,size=200k " + mnt.string());
    const CommandResult d =
        run_command(dem + " run " + scene + " --out " + (mnt / "x.h5").string() + " --threads 1");
    EXPECT_EQ(d.exit_code, 1) << d.out;
    EXPECT_NE(d.out.find("No space left on device"), std::string::npos) << d.out;
    EXPECT_EQ(stray_tmp(), 0);
    EXPECT_FALSE(fs::exists(mnt / "x.h5"));

    // Room for the consolidation but not for the reference's checkpoints (21 series columns since
    // run files of version 5), with the database still writable to record the failure.
    run_command("mount -o remount,size=2000k " + mnt.string());
    const std::string dir = (mnt / "study").string();
    const CommandResult r =
        run_command(bin + " run " + smoke + " --workdir " + dir + " --threads-per-run 1");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("`campaign resume " + dir + "` retries"), std::string::npos) << r.out;
    EXPECT_EQ(stray_tmp(), 0);
    const CommandResult st = run_command(bin + " status " + dir);
    EXPECT_NE(st.out.find("failed=1"), std::string::npos) << st.out;
    EXPECT_EQ(st.out.find("running="), std::string::npos) << st.out;

    run_command("mount -o remount,size=30M " + mnt.string());
    const CommandResult again = run_command(bin + " resume " + dir + " --threads-per-run 1");
    EXPECT_EQ(again.exit_code, 0) << again.out;
    EXPECT_NE(again.out.find("retrying 1 run(s)"), std::string::npos) << again.out;
    EXPECT_EQ(drops(dir), *baseline);
    run_command("umount " + mnt.string());
}

// A failing disk without root (tests/support/fault_inject.c): a checkpoint that cannot be written
// fails its run (recorded as failed, retried once), a database commit that fails stops the
// campaign with the database named; both exit 1 with the cause and leave no temporary file, and
// once the fault is gone a resume gives the undisturbed table.
TEST_F(Campaign, AFailingCheckpointOrDatabaseWriteStopsCleanlyAndAResumeGivesTheSameTable) {
    const std::string preload = std::string("LD_PRELOAD=") + GOUGE_FAULT_LIB +
                                " ASAN_OPTIONS=${ASAN_OPTIONS}:verify_asan_link_order=0 ";
    auto stray_tmp = [](const fs::path& d) {
        int n = 0;
        for (const auto& e : fs::recursive_directory_iterator(d))
            n += e.path().string().find(".tmp") != std::string::npos;
        return n;
    };
    struct Case {
        std::string name, fault, file, cause;
    };
    for (const Case& c :
         {Case{"checkpoint_fault", "write:1:ENOSPC:/cp_", "/cp_", "No space left on device"},
          Case{"database_fault", "write:120:EIO:campaign.db", "campaign.db", "disk I/O error"}}) {
        const fs::path dir = *root / c.name;
        fs::remove_all(dir);
        const CommandResult r =
            run_command("GOUGE_FAULT='" + c.fault + "' " + preload + bin + " run " + smoke +
                        " --workdir " + dir.string() + " --threads-per-run 1");
        EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.out;
        const size_t at = r.out.find(c.cause);
        ASSERT_NE(at, std::string::npos) << c.name << ": " << r.out;
        const std::string line = r.out.substr(r.out.rfind('\n', at) + 1,
                                              r.out.find('\n', at) - r.out.rfind('\n', at) - 1);
        EXPECT_NE(line.find(c.file), std::string::npos) << line;
        EXPECT_EQ(stray_tmp(dir), 0) << c.name;
        const CommandResult st = run_command(bin + " status " + dir.string());
        EXPECT_EQ(st.exit_code, 0) << st.out;
        EXPECT_EQ(st.out.find("running="), std::string::npos) << st.out;
        resume_gives_the_baseline(dir);
    }
}

// Files of finished stages deleted or corrupted between two `campaign run`s: the resume reads
// every one whole against its checksums, says which are broken, runs again only those runs (the
// reference from its latest checkpoint) and ends with the undisturbed table.
TEST_F(Campaign, FilesBrokenBeforeAResumeAreFoundAndOnlyTheirRunsRunAgain) {
    const fs::path dir = *root / "broken_files";
    fs::remove_all(dir);
    fs::copy(*root / "reference", dir, fs::copy_options::recursive);
    fs::remove(dir / ".lock");
    std::string reference, control, perturbed;  // their ids
    {
        gouge::db::Store store((dir / "campaign.db").string());
        for (const auto& r : store.runs()) {
            if (r.kind == "reference" && reference.empty()) reference = r.id;
            if (r.kind == "perturbed" && r.amplitude == 0.0 && !r.twin && control.empty())
                control = r.id;
            if (r.kind == "perturbed" && r.amplitude > 0.0 && r.vibration_index == 1 &&
                perturbed.empty())
                perturbed = r.id;
        }
        ASSERT_FALSE(reference.empty() || control.empty() || perturbed.empty());
        auto output = [&](const std::string& id) { return dir / store.run(id)->output; };
        fs::remove(output(control));
        for (const std::string& id : {reference, perturbed}) {  // 64 bytes in the middle
            const fs::path f = output(id);
            std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
            io.seekp(static_cast<std::streamoff>(fs::file_size(f) / 2));
            io.write(std::string(64, '\xA5').data(), 64);
        }
    }
    const CommandResult r = run_command(bin + " resume " + dir.string() + " --threads-per-run 1");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    for (const std::string& id : {reference, control, perturbed})
        EXPECT_NE(r.out.find(" run " + id.substr(0, 12)), std::string::npos) << id << r.out;
    EXPECT_NE(
        r.out.find("missing; the perturbed run " + control.substr(0, 12) + " at 40 MPa runs again"),
        std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("3 missing or corrupt"), std::string::npos) << r.out;
    EXPECT_EQ(drops(dir), *baseline);
    gouge::db::Store store((dir / "campaign.db").string(), true);
    for (const auto& row : store.runs()) {
        const bool broken = row.id == reference || row.id == control || row.id == perturbed;
        EXPECT_EQ(row.attempts, broken ? 2 : 1) << row.id << " " << row.kind;
    }
    // Nothing broken now: the next resume only checks.
    const CommandResult again = run_command(bin + " resume " + dir.string());
    EXPECT_NE(again.out.find("all intact"), std::string::npos) << again.out;
}

// SIGTERM (or SIGINT) to `campaign run`: the runs in flight stop between steps within seconds and
// go back to pending, nothing half-written keeps a name, the exit says how to resume; the resume
// gives the undisturbed table. While it runs, `status` and `query` work beside it.
TEST_F(Campaign, AStopSignalEndsTheCampaignCleanlyAndAResumeFinishesIt) {
    const fs::path dir = *root / "stopped";
    fs::remove_all(dir);
    const auto t0 = std::chrono::steady_clock::now();
    // While it runs, status and query read the database beside the writer (WAL): at 2.5 s.
    const fs::path during = *root / "stopped_during.txt";
    const CommandResult r =
        run_command("(sleep 2.5; " + bin + " status " + dir.string() + " && " + bin + " query " +
                    dir.string() + " runs) > " + during.string() + " 2>&1 & " +
                    "timeout --preserve-status -s TERM 4 " + bin + " run " + smoke + " --workdir " +
                    dir.string() + " --threads-per-run 1 2>&1; rc=$?; wait; exit $rc");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.out.find("runs done, 0 failed, 0 not run") != std::string::npos)
        GTEST_SKIP() << "the study finished before the signal";
    EXPECT_EQ(r.exit_code, 143) << r.out;
    std::stringstream seen;
    seen << std::ifstream(during).rdbuf();
    EXPECT_NE(seen.str().find("running "), std::string::npos) << seen.str();   // status, live
    EXPECT_NE(seen.str().find("(10 rows)"), std::string::npos) << seen.str();  // query, live
    EXPECT_NE(r.out.find("stopped by SIGTERM"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("`campaign resume " + dir.string() + "` continues"), std::string::npos)
        << r.out;
    EXPECT_LT(seconds, 10.0);
    for (const auto& e : fs::recursive_directory_iterator(dir))
        EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    const CommandResult st = run_command(bin + " status " + dir.string());
    EXPECT_EQ(st.out.find("running="), std::string::npos) << st.out;
    resume_gives_the_baseline(dir);
}

// The same under mpirun: the signal reaches the scheduler (rank 0), which tells the busy worker
// ranks to stop between steps; the runs in flight go back to pending. (mpirun itself exits at
// once and may end the ranks before rank 0 has recorded that: status then shows the run as
// interrupted, not running, and the resume continues it all the same.)
TEST_F(Campaign, AStopSignalUnderMpirunStopsTheWorkersAndAResumeFinishesIt) {
    const fs::path dir = *root / "stopped_mpi";
    fs::remove_all(dir);
    run_command("timeout --preserve-status -s TERM 4 " +
                smoke_under_mpirun(2, dir, "--threads-per-run 1"));
    std::string st;
    for (int k = 0; k < 100; ++k) {  // until rank 0 has let go of the folder
        st = run_command(bin + " status " + dir.string()).out;
        if (st.find("not running:") != std::string::npos) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    EXPECT_EQ(st.find("running="), std::string::npos) << st;
    resume_gives_the_baseline(dir);
}

// clock_advance on the smoke study, whose short reference does not slip again after the
// vibration times: the chosen runs and the twins carry the option (and the query lists them), the
// reference has no next slip, so no run goes on longer and every measure is the undisturbed one.
TEST_F(Campaign, ClockAdvanceRunsAreListedAndWithoutANextSlipChangeNothing) {
    const fs::path dir = *root / "clock";
    fs::remove_all(dir);
    const fs::path file =
        smoke_variant(dir, "smoke_clock.json",
                      {{"clock_advance", {{"pressure_MPa", 40}, {"amplitudes", {1e-4}}}}});
    const CommandResult r = run_command(bin + " run " + file.string() + " --workdir " +
                                        (dir / "study").string() + " --threads-per-run 1");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const CommandResult q =
        run_command(bin + " query " + (dir / "study").string() + " clock-advance --format json");
    ASSERT_EQ(q.exit_code, 0) << q.out;
    const json rows = json::parse(q.out);
    ASSERT_EQ(rows.size(), 4u) << q.out;  // 2 times x (1e-4 and the twin)
    for (const json& row : rows) {
        EXPECT_TRUE(row["amplitude"] == 1e-4 || row["twin"] == 1) << row.dump();
        EXPECT_TRUE(row["ref_next_slip"].is_null()) << row.dump();
    }
    EXPECT_EQ(measures_only(drops(dir / "study")), measures_only(*baseline));
}

// The smoke study with a longer reference and `times` as its vibration times, run with two jobs
// and with one (no fork can start early then); the two folders and the two-job run's log.
struct SideBySide {
    fs::path two_jobs, one_job;
    std::string log;
};
SideBySide run_side_by_side(const fs::path& dir, const json& times) {
    fs::remove_all(dir);
    const fs::path file = smoke_variant(
        dir, "smoke_long.json", {{"shear", {{"duration", 4.0}}}, {"vibration_times", times}});
    SideBySide out{dir / "two_jobs", dir / "one_job", ""};
    for (const int jobs : {2, 1}) {
        const CommandResult r = run_command(bin + " run " + file.string() + " --workdir " +
                                            (jobs == 2 ? out.two_jobs : out.one_job).string() +
                                            " --threads-per-run 1 --jobs " + std::to_string(jobs));
        EXPECT_EQ(r.exit_code, 0) << r.out;
        if (jobs == 2) out.log = r.out;
    }
    return out;
}

// Every table of the two folders is the same.
void expect_the_same_tables(const SideBySide& s) {
    EXPECT_EQ(drops(s.two_jobs), drops(s.one_job));
    for (const char* table : {"energies", "thresholds", "clock-advance"}) {
        auto csv = [&](const fs::path& dir) {
            return run_command(bin + " query " + dir.string() + " " + table + " --format csv").out;
        };
        EXPECT_EQ(csv(s.two_jobs), csv(s.one_job)) << table;
    }
    const std::string forks = " --sql 'SELECT * FROM fork_points ORDER BY vibration_index'";
    EXPECT_EQ(run_command(bin + " query " + s.two_jobs.string() + forks).out,
              run_command(bin + " query " + s.one_job.string() + forks).out);
}

// Forks start while the reference still runs: with a listed time, the fork point is made once
// the reference has written a checkpoint past it, so beside a long reference the first control
// is done before the reference is. The tables are those of one job at a time (no early fork).
// The first control of the folder finished before its reference did (a fork beside it).
void expect_a_control_done_before_the_reference(const fs::path& dir) {
    const CommandResult q =
        run_command(bin + " query " + dir.string() +
                    " --sql \"SELECT kind, finished FROM runs WHERE kind = 'reference' OR "
                    "(amplitude = 0 AND twin IS NULL)\" --format json");
    ASSERT_EQ(q.exit_code, 0) << q.out;
    double reference = NAN, control = INFINITY;
    for (const json& row : json::parse(q.out)) {
        const double finished = row["finished"].get<double>();
        if (row["kind"] == "reference")
            reference = finished;
        else
            control = std::min(control, finished);
    }
    EXPECT_LT(control, reference) << q.out;
}

TEST_F(Campaign, ForksOfListedTimesStartWhileTheReferenceRunsWithTheTablesOfOneJob) {
    const SideBySide s = run_side_by_side(*root / "early_forks", {{"times", {0.35}}});
    expect_a_control_done_before_the_reference(s.two_jobs);
    expect_the_same_tables(s);
}

// Times picked online are decided from the part of the reference already run, whenever the
// scheduler looks: two jobs (forks beside the reference) give the tables of one.
TEST_F(Campaign, TimesPickedOnlineGiveTheTablesOfOneJob) {
    const SideBySide s =
        run_side_by_side(*root / "online_picks",
                         {{"times", nullptr}, {"count", 2}, {"after", 0.1}, {"pick", "online"}});
    EXPECT_NE(s.log.find("vibration time 1 of 2 picked online"), std::string::npos) << s.log;
    expect_a_control_done_before_the_reference(s.two_jobs);
    expect_the_same_tables(s);
}

TEST_F(Campaign, ASecondRunOnABusyFolderIsRefused) {
    const fs::path dir = *root / "reference";
    const int fd = ::open((dir / ".lock").c_str(), O_RDWR);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const CommandResult r = run_command(bin + " run " + smoke + " --workdir " + dir.string());
    ::close(fd);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("is being run by another process"), std::string::npos) << r.out;
}

struct BadCase {
    const char* name;
    const char* patch;     // JSON merged into the smoke campaign
    const char* expected;  // part of the error message
};

class BadCampaign : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCampaign, IsRejectedWithFileKeyAndExpectation) {
    const BadCase c = GetParam();
    const fs::path dir = scratch_dir(std::string("bad_") + c.name);
    json doc = json::parse(std::ifstream(smoke));
    doc["scene"] = std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json";
    doc.merge_patch(json::parse(c.patch));
    const fs::path file = dir / "campaign.json";
    write_text(file, doc.dump(1));
    const CommandResult r =
        run_command(bin + " run " + file.string() + " --workdir " + (dir / "w").string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find(file.string() + ": "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.expected), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "w" / "campaign.db"));
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, BadCampaign,
    ::testing::Values(
        BadCase{"unknown_key", R"({"amplitude": [1]})", "/amplitude: unknown key"},
        BadCase{"negative_pressure", R"({"pressures_MPa": [-4]})",
                "/pressures_MPa/0 = -4: must be > 0 (MPa)"},
        BadCase{"amplitude", R"({"amplitudes": [1e-5, "big"]})",
                "/amplitudes/1 = \"big\": must be in [0, 1] (L0)"},
        BadCase{"missing_scene", R"({"scene": null})", "/scene: missing"},
        BadCase{"late_time", R"({"vibration_times": {"times": [5.0]}})",
                "must lie in [fork_lead, shear duration - 0.1]"},
        BadCase{"fork_lead", R"({"vibration": {"fork_lead": 0.01}})",
                "/vibration/fork_lead = 0.01: must be >= 10 tau"},
        BadCase{"velocity", R"({"shear": {"velocity": 0}})",
                "/shear/velocity = 0: must be > 0 (L0/t0)"},
        BadCase{"twins", R"({"twins": 1.5})", "/twins = 1.5: must be an integer"},
        BadCase{"many_twins", R"({"twins": 11})", "/twins = 11: must be an integer in [0, 10]"},
        BadCase{"extension", R"({"extension": -0.1})", "/extension = -0.1: must be >= 0 (t0)"},
        BadCase{"clock_pressure", R"({"clock_advance": {"pressure_MPa": 4, "amplitudes": [1e-5]}})",
                "/clock_advance/pressure_MPa = 4: must be one of /pressures_MPa"},
        BadCase{"clock_amplitude",
                R"({"clock_advance": {"pressure_MPa": 40, "amplitudes": [3e-5]}})",
                "/clock_advance/amplitudes/0 = 3e-05: must be one of /amplitudes"},
        BadCase{"clock_times",
                R"({"clock_advance": {"pressure_MPa": 40, "amplitudes": [1e-4], "times": 3}})",
                "/clock_advance/times = 3: needs vibration times picked at pressure_MPa"},
        BadCase{"clock_times_count",
                R"({"vibration_times": {"times": null, "count": 2, "after": 0.2},
                    "clock_advance": {"pressure_MPa": 40, "amplitudes": [1e-4], "times": 3}})",
                "/clock_advance/times = 3: must be at most the count of vibration times at "
                "pressure_MPa (2)"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

}  // namespace

// A scene its first run would refuse (here a step past the time-step guard) is bad input: exit 2
// with the guard's message before the folder is made or anything runs, not a failed run.
TEST(CampaignPreflight, AStepTheGuardRefusesIsBadInputBeforeAnythingRuns) {
    const fs::path dir =
        fs::temp_directory_path() / ("gouge-preflight-" + std::to_string(getpid()));
    fs::remove_all(dir);
    json scene =
        json::parse(std::ifstream(std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json"));
    scene["run"]["dt"] = 4e-5;  // 0.9 x sqrt(m/k): past the guard's 0.5
    const fs::path file = smoke_variant(dir / "spec", "big_dt.json", {{"scene", scene}});
    const fs::path work = dir / "work";
    const CommandResult r =
        run_command(bin + " run " + file.string() + " --workdir " + work.string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("/run/dt = 4e-05: must be <="), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(work)) << "nothing is set up for a study that cannot run";
    fs::remove_all(dir);
}
