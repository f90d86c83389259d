// `dem run` and `dem inspect` as a user calls them: exit codes, one-line errors naming file, key
// and expectation, the stability guard and the blow-up detector.

#include "io/run_file.hpp"
#include "support/command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

using namespace gouge::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string dem = std::string(GOUGE_BINARY_DIR) + "/bin/dem";

// A small frictional packing between Z walls: 3 x 3 x 2 spheres on a lattice of spacing 1.
json small_scene() {
    json rows = json::array();
    int id = 1;
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 3; ++x)
                rows.push_back({id++, 0.5 + x * 1.0, 0.5 + y * 1.0, 0.5 + z * 0.99,
                                0.45 + 0.01 * ((x + y + z) % 3), 0, 0.01 * x, -0.01 * y, 0, 0, 0,
                                0});
    return {{"particles", {{"inline", rows}}},
            {"box", {{"periodic_x", false}}},
            {"walls",
             {{{"axis", "z"}, {"position", 0.0}, {"side", "+"}, {"stiffness", 5.954e7}},
              {{"axis", "z"}, {"position", 1.95}, {"side", "-"}, {"stiffness", 5.954e7}}}},
            {"materials",
             {{{"between", {"gouge", "gouge"}},
               {"law", "hooke_cundall_strack"},
               {"kn", 5.954e7},
               {"ks", 5.954e7},
               {"mu_static", 0.4},
               {"mu_dynamic", 0.4}}}},
            {"run", {{"dt", 1.5e-5}, {"steps", 200}, {"sample_every", 10}}}};
}

class DemCli : public ::testing::Test {
protected:
    void SetUp() override { dir = scratch_dir("dem_cli"); }
    std::string scene_file(const json& scene, const std::string& name = "scene.json") {
        const fs::path p = dir / name;
        write_text(p, scene.dump(2));
        return p.string();
    }
    fs::path dir;
};

TEST_F(DemCli, RunsAScene_WritesARunFile_AndInspectDescribesIt) {
    const std::string scene = scene_file(small_scene());
    const std::string out = (dir / "run.h5").string();
    const CommandResult r = run_command(dem + " run " + scene + " --out " + out + " --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("particle-steps/s"), std::string::npos);
    ASSERT_TRUE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".tmp"));
    const CommandResult i = run_command(dem + " inspect " + out);
    ASSERT_EQ(i.exit_code, 0) << i.out;
    EXPECT_NE(i.out.find("step 200"), std::string::npos) << i.out;
    EXPECT_NE(i.out.find("particles 18"), std::string::npos) << i.out;
    EXPECT_NE(i.out.find("21 samples"), std::string::npos) << i.out;
}

TEST_F(DemCli, RunFileHasAnXdmfSidecarForParaView) {
    const std::string out = (dir / "view.h5").string();
    ASSERT_EQ(run_command(dem + " run " + scene_file(small_scene()) + " --out " + out).exit_code,
              0);
    std::ifstream in(dir / "view.xmf");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("view.h5:/state/position"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("NumberOfElements=\"18\""), std::string::npos);
}

TEST_F(DemCli, CheckpointAtTimesAndForkWithADrivePatch) {
    json s = small_scene();
    s["boundary_sets"] = {{{"name", "bottom"}, {"select", {{"ids", {1, 2, 3}}}}}};
    const std::string scene = scene_file(s);
    const std::string out = (dir / "cp.h5").string();
    const CommandResult r =
        run_command(dem + " run " + scene + " --out " + out + " --checkpoint-at 0.0015,0.00225");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const std::string cp1 = (dir / "cp_000000000100.h5").string();
    ASSERT_TRUE(fs::exists(cp1));
    ASSERT_TRUE(fs::exists(dir / "cp_000000000150.h5"));
    write_text(dir / "vib.json",
               R"({"boundary_sets": [{"name": "bottom", "y": {"vibration": {"amplitude": 1e-4,
                   "frequency": 1000, "tau": 0.0005, "duration": 0.001, "t_prime": 0.0025}}}]})");
    const CommandResult f =
        run_command(dem + " run --restart " + cp1 + " --drive " + (dir / "vib.json").string() +
                    " --out " + (dir / "fork.h5").string() + " --steps 100");
    ASSERT_EQ(f.exit_code, 0) << f.out;
    EXPECT_NE(run_command(dem + " inspect " + (dir / "fork.h5").string()).out.find("step 200"),
              std::string::npos);
    // A patch naming an unknown set is bad input.
    write_text(dir / "bad.json", R"({"boundary_sets": [{"name": "nowhere"}]})");
    const CommandResult b =
        run_command(dem + " run --restart " + cp1 + " --drive " + (dir / "bad.json").string() +
                    " --out " + (dir / "bad.h5").string() + " --steps 10");
    EXPECT_EQ(b.exit_code, 2);
    EXPECT_NE(b.out.find("/boundary_sets/0/name = \"nowhere\": must name a boundary set"),
              std::string::npos)
        << b.out;
}

TEST_F(DemCli, RestartContinuesTheRun) {
    const std::string scene = scene_file(small_scene());
    const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
    ASSERT_EQ(run_command(dem + " run " + scene + " --out " + a + " --steps 100").exit_code, 0);
    const CommandResult r =
        run_command(dem + " run --restart " + a + " --out " + b + " --steps 50");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(run_command(dem + " inspect " + b).out.find("step 150"), std::string::npos);
}

// --skin replaces the scene's or the run file's skin; the run is the same bit for bit.
TEST_F(DemCli, ASkinFromTheCommandLineChangesTheListNotTheRun) {
    const std::string scene = scene_file(small_scene());
    const std::string a = (dir / "a.h5").string(), b = (dir / "b.h5").string(),
                      c = (dir / "c.h5").string(), half = (dir / "half.h5").string();
    ASSERT_EQ(run_command(dem + " run " + scene + " --out " + a + " --steps 400").exit_code, 0);
    ASSERT_EQ(
        run_command(dem + " run " + scene + " --out " + b + " --steps 400 --skin 0.005").exit_code,
        0);
    ASSERT_EQ(run_command(dem + " run " + scene + " --out " + half + " --steps 200").exit_code, 0);
    const CommandResult r =
        run_command(dem + " run --restart " + half + " --out " + c + " --steps 200 --skin 0.5");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const gouge::RestoredRun ra = gouge::read_run_file(a), rb = gouge::read_run_file(b),
                             rc = gouge::read_run_file(c);
    EXPECT_EQ(ra.sim.skin, 0.1);
    EXPECT_EQ(rb.sim.skin, 0.005);
    EXPECT_EQ(rc.sim.skin, 0.5);
    for (const gouge::RestoredRun* o : {&rb, &rc}) {
        EXPECT_EQ(o->sim.step, 400);
        EXPECT_EQ(std::memcmp(ra.sim.p.x.data(), o->sim.p.x.data(), sizeof(double) * 3 * 18), 0);
        EXPECT_EQ(std::memcmp(ra.sim.p.v.data(), o->sim.p.v.data(), sizeof(double) * 3 * 18), 0);
    }
    const CommandResult bad = run_command(dem + " run " + scene + " --out " + b + " --skin nan");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.out.find("--skin: expected a skin in [1e-6, 10] L0"), std::string::npos)
        << bad.out;
}

// SIGINT or SIGTERM: the run stops between steps within a second, writes nothing under the final
// name (no .tmp either), says so, and exits 128 + signal; the checkpoints before it stay whole.
TEST_F(DemCli, AStopSignalEndsTheRunCleanlyWithoutItsOutput) {
    json s = small_scene();
    s["run"]["steps"] = 50000000;  // far longer than the test waits
    const std::string scene = scene_file(s);
    for (const char* sig : {"INT", "TERM"}) {
        const fs::path out = dir / (std::string("stopped_") + sig + ".h5");
        // The signal comes once the first checkpoint is written (a loaded machine may take a
        // while to get there); the shell reports how long the stop took after it, and a run
        // that does not stop is killed after 2 minutes.
        const std::string first = (dir / (std::string("stopped_") + sig + "_")).string();
        const CommandResult r = run_command(
            "timeout -s KILL 120 sh -c '" + dem + " run " + scene + " --out " + out.string() +
            " --checkpoint-at 0.002 --checkpoint-every 0.5 & p=$!; i=0; "
            "until ls " +
            first +
            "*.h5 >/dev/null 2>&1 || [ $i -ge 1200 ]; do sleep 0.05; "
            "i=$((i+1)); done; t1=$(date +%s%N); kill -" +
            sig +
            " $p; wait $p; s=$?; "
            "echo stop_ns $(( $(date +%s%N) - t1 )); exit $s'");
        const size_t at = r.out.find("stop_ns ");
        ASSERT_NE(at, std::string::npos) << r.out;
        const double seconds = std::stod(r.out.substr(at + 8)) * 1e-9;
        EXPECT_EQ(r.exit_code, std::string(sig) == "INT" ? 130 : 143) << r.out;
        EXPECT_NE(r.out.find(std::string("stopped by SIG") + sig), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("not written"), std::string::npos) << r.out;
        EXPECT_LT(seconds, 5.0);  // between two steps: promptly
        EXPECT_FALSE(fs::exists(out));
        int checkpoints = 0;
        for (const auto& e : fs::directory_iterator(dir)) {
            EXPECT_NE(e.path().extension(), ".tmp") << e.path();
            if (e.path().filename().string().rfind("stopped_" + std::string(sig) + "_", 0) == 0 &&
                e.path().extension() == ".h5") {
                ++checkpoints;
                EXPECT_EQ(run_command(dem + " inspect " + e.path().string()).exit_code, 0);
            }
        }
        EXPECT_GT(checkpoints, 0);
    }
}

// A failing disk without root: tests/support/fault_inject.c fails the Nth write or sync of a file
// (and every later one). Each write path of `dem run` — the run file, its fsync, the XDMF
// sidecar, a checkpoint — ends with exit 1 and one line naming the file and the system's cause,
// and leaves no temporary file and no half-written result under a final name.
TEST_F(DemCli, AFailingWriteOrSyncEndsTheRunWithTheFileAndTheCause) {
    const std::string scene = scene_file(small_scene());
    struct Case {
        std::string fault, file, cause;
        bool run_file_kept;  // the run file is whole; only its sidecar failed
    };
    const std::vector<Case> cases = {
        {"write:1:ENOSPC:run.h5", "run.h5.tmp", "No space left on device", false},
        {"write:12:EIO:run.h5", "run.h5.tmp", "Input/output error", false},
        {"sync:1:EIO:run.h5", "run.h5.tmp: fsync failed", "Input/output error", false},
        {"write:1:ENOSPC:run.xmf", "run.xmf", "No space left on device", true},
        {"write:3:ENOSPC:run_0000", "run_0000", "No space left on device", false},
    };
    for (const Case& c : cases) {
        fs::remove_all(dir / "out");
        fs::create_directories(dir / "out");
        const CommandResult r = run_command(
            "GOUGE_FAULT='" + c.fault + "' LD_PRELOAD=" + GOUGE_FAULT_LIB +
            " ASAN_OPTIONS=${ASAN_OPTIONS}:verify_asan_link_order=0 " + dem + " run " + scene +
            " --out " + (dir / "out" / "run.h5").string() + " --checkpoint-every 0.001");
        EXPECT_EQ(r.exit_code, 1) << c.fault << ": " << r.out;
        const std::string last = r.out.substr(r.out.rfind("error: "));
        EXPECT_NE(last.find(c.file), std::string::npos) << c.fault << ": " << r.out;
        EXPECT_NE(last.find(c.cause), std::string::npos) << c.fault << ": " << r.out;
        EXPECT_EQ(std::count(last.begin(), last.end(), '\n'), 1) << last;
        for (const auto& e : fs::directory_iterator(dir / "out"))
            EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << c.fault;
        EXPECT_EQ(fs::exists(dir / "out" / "run.h5"), c.run_file_kept) << c.fault;
    }
    // Without the fault the same command writes the run.
    fs::remove_all(dir / "out");
    fs::create_directories(dir / "out");
    EXPECT_EQ(run_command(dem + " run " + scene + " --out " + (dir / "out" / "run.h5").string())
                  .exit_code,
              0);
}

// Input that parses but asks for the absurd is refused with exit 2 before any work, by the
// stated rules of io/cost_guard.hpp; --force lifts them.
TEST_F(DemCli, AbsurdRequestsAreRefusedBeforeAnyWorkAndForceLiftsTheGuards) {
    auto refused = [&](const json& scene, const std::string& extra, const std::string& what) {
        const auto start = std::chrono::steady_clock::now();
        const CommandResult r = run_command(dem + " run " + scene_file(scene) + " --out " +
                                            (dir / "absurd.h5").string() + " " + extra);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        EXPECT_EQ(r.exit_code, 2) << what << ": " << r.out;
        EXPECT_NE(r.out.find(what), std::string::npos) << r.out;
        EXPECT_LT(seconds, 5.0) << what;
        EXPECT_FALSE(fs::exists(dir / "absurd.h5"));
    };
    json tiny_dt = small_scene();
    tiny_dt["run"]["dt"] = 1e-300;
    refused(tiny_dt, "", "/run/dt = 1e-300: below 1e-06 x the critical step");
    json endless = small_scene();
    endless["run"].erase("steps");
    endless["run"]["until"] = 1e300;
    refused(endless, "", "/run/until = 1e+300: with /run/dt = 1.5e-05 gives more than 4e18 steps");
    refused(small_scene(), "--steps 1000000000000",
            "particle-steps, above the cap of 1e+13 (about 12 days at 1e7 particle-steps/s)");
    refused(small_scene(), "--until 1e300", "gives more than 4e18 steps");
    json dust =
        json::parse(read_text(std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json"));
    dust["particles"]["generate"]["gouge_radii"] = {1e-9, 2e-9};
    refused(dust, "", "/particles/generate: generate: about 5.");
    // Forced, the tiny step runs (for the steps asked).
    const CommandResult forced = run_command(dem + " run " + scene_file(tiny_dt) + " --out " +
                                             (dir / "forced.h5").string() + " --steps 5 --force");
    EXPECT_EQ(forced.exit_code, 0) << forced.out;
}

// Found by fuzzing (tests/fuzz/crashes/scene_json): a number beyond double range ended dem in
// std::terminate; it is bad JSON, exit 2.
TEST_F(DemCli, ANumberBeyondDoubleRangeIsBadJsonNotACrash) {
    write_text(dir / "huge.json", R"({"run": {"dt": 1e400}})");
    const CommandResult r = run_command(dem + " run " + (dir / "huge.json").string() + " --out " +
                                        (dir / "huge.h5").string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("huge.json: not valid JSON"), std::string::npos) << r.out;
}

TEST_F(DemCli, UnknownKeyIsRejectedWithFileAndPath) {
    json s = small_scene();
    s["run"]["dtt"] = 1e-5;
    const std::string scene = scene_file(s);
    const CommandResult r =
        run_command(dem + " run " + scene + " --out " + (dir / "x.h5").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find(scene + ": /run/dtt: unknown key"), std::string::npos) << r.out;
}

TEST_F(DemCli, BadValuesAreAllReportedWithTheirExpectation) {
    json s = small_scene();
    s["run"]["dt"] = -1;
    s["materials"][0]["mu_static"] = "high";
    s["walls"][0]["axis"] = "w";
    const std::string scene = scene_file(s);
    const CommandResult r =
        run_command(dem + " run " + scene + " --out " + (dir / "x.h5").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("/run/dt = -1: must be > 0 (t0)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("/materials/0/mu_static = \"high\": must be a number"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("/walls/0/axis = \"w\": must be one of \"x\", \"y\", \"z\""),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(dir / "x.h5"));
}

// The settle rule's step cap. The smoke scene reaches its 40 MPa within 0.1 % by t = 2.0; with an
// energy threshold no run meets, only the stress can be accepted at the cap.
TEST_F(DemCli, UnsettledAtTheCapFailsUnlessTheStressAloneIsAccepted) {
    json s = json::parse(read_text(std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json"));
    s["run"]["settle"]["kinetic_energy"] = 1e-30;
    const std::string out = (dir / "c.h5").string();
    auto run = [&](std::int64_t steps) {
        s["run"]["steps"] = steps;
        return run_command(dem + " run " + scene_file(s) + " --out " + out + " --threads 2");
    };
    // Default (fail): exit 1, the state named, no file.
    CommandResult r = run(2000);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("did not settle within 2000 steps"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
    // accept_stress, but the cap comes before the stress: still a failure.
    s["run"]["settle"]["at_limit"] = "accept_stress";
    r = run(2000);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_FALSE(fs::exists(out));
    // accept_stress with the stress reached (t = 2.1): a warning, and the run file.
    r = run(140000);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("[warn]"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("accepted on the stress alone"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(out));
    // Anything else is bad input.
    s["run"]["settle"]["at_limit"] = "ignore";
    r = run(2000);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("/run/settle/at_limit = \"ignore\": must be one of \"fail\", "
                         "\"accept_stress\""),
              std::string::npos)
        << r.out;
}

// A settle rule is judged on samples. Zero steps take none: the run file of the state as it was,
// reported not settled, as any zero-step run writes its file; three steps are judged, and fail.
TEST_F(DemCli, ASettleRuleWithZeroStepsWritesTheFileNotSettled) {
    const std::string scene = std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json";
    const std::string out = (dir / "zero.h5").string();
    CommandResult r = run_command(dem + " run " + scene + " --steps 0 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("[warn] " + out + ": zero steps, so not settled (t = 0)"),
              std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("settled at t="), std::string::npos) << r.out;
    const CommandResult i = run_command(dem + " inspect " + out);
    ASSERT_EQ(i.exit_code, 0) << i.out;
    EXPECT_NE(i.out.find("step 0"), std::string::npos) << i.out;
    const std::string few = (dir / "few.h5").string();
    r = run_command(dem + " run " + scene + " --steps 3 --out " + few);
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("did not settle within 3 steps (t = 4.5e-05): normal stress"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(few));
}

TEST_F(DemCli, MissingMaterialAndMissingParticleFileAreBadInput) {
    json s = small_scene();
    s["materials"] = json::array();
    CommandResult r =
        run_command(dem + " run " + scene_file(s) + " --out " + (dir / "x.h5").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("no material between \"gouge\" and \"gouge\""), std::string::npos)
        << r.out;
    s = small_scene();
    s["particles"] = {{"file", "nowhere.txt"}};
    r = run_command(dem + " run " + scene_file(s) + " --out " + (dir / "x.h5").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("nowhere.txt: cannot open the particle file"), std::string::npos) << r.out;
}

TEST_F(DemCli, MalformedParticleFileNamesTheLine) {
    write_text(dir / "bad.txt", "# id x y z r group\n1 0 0 0 0.5 gouge\n2 1 0 0 0.5\n");
    json s = small_scene();
    s["particles"] = {{"file", "bad.txt"}};
    const CommandResult r =
        run_command(dem + " run " + scene_file(s) + " --out " + (dir / "x.h5").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("bad.txt:3: expected 6 columns"), std::string::npos) << r.out;
}

TEST_F(DemCli, ThreeTimesTheCriticalStepIsRefused_AndForcedItIsCaughtAsBlowUp) {
    // Critical step sqrt(m/k) of the smallest sphere (r = 0.45): 6.4e-5.
    json s = small_scene();
    s["run"]["dt"] = 3 * 6.4e-5;
    s["run"]["steps"] = 20000;
    const std::string scene = scene_file(s);
    const std::string out = (dir / "blow.h5").string();
    CommandResult r = run_command(dem + " run " + scene + " --out " + out);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("/run/dt = 0.000192: must be <= "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--force"), std::string::npos);
    r = run_command(dem + " run " + scene + " --out " + out + " --force");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("blow-up at step"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out)) << "no NaN-filled run file is written";
}

TEST_F(DemCli, CorruptCheckpointIsRefusedWithExitCode2) {
    write_text(dir / "junk.h5", "this is not hdf5");
    const CommandResult r = run_command(dem + " run --restart " + (dir / "junk.h5").string() +
                                        " --out " + (dir / "y.h5").string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.out.find("not a readable HDF5 file"), std::string::npos) << r.out;
}

TEST_F(DemCli, HelpAndUsageErrors) {
    EXPECT_EQ(run_command(dem + " --help").exit_code, 0);
    EXPECT_EQ(run_command(dem + " run --help").exit_code, 0);
    EXPECT_EQ(run_command(dem + " run").exit_code, 2);
    EXPECT_EQ(run_command(dem + " frobnicate").exit_code, 2);
}

}  // namespace

// The pessimistic estimate beside the single-contact sqrt(m/k): a free gouge sphere that spins,
// held by the nominal 6 contacts, gives 2 / sqrt(6 x 3.5) = 0.4364 of it. A step past the
// estimate but within the guard runs with one warning; below the estimate, no warning.
TEST_F(DemCli, TheEstimateCountsSpinAndCoordination_AndAStepPastItIsWarnedNotRefused) {
    json s = small_scene();
    s["run"]["steps"] = 20;
    CommandResult r =
        run_command(dem + " run " + scene_file(s) + " --out " + (dir / "a.h5").string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const size_t at = r.out.find("(critical ");
    ASSERT_NE(at, std::string::npos) << r.out;
    const double critical = std::stod(r.out.substr(at + 10));
    const size_t e = r.out.find("estimate ", at);
    ASSERT_NE(e, std::string::npos) << r.out;
    const double estimate = std::stod(r.out.substr(e + 9));
    EXPECT_NEAR(estimate / critical, 2.0 / std::sqrt(21.0), 1e-5);
    EXPECT_EQ(r.out.find("[warn]"), std::string::npos) << "the paper's dt is below both";

    s["run"]["dt"] = 0.47 * critical;  // past the estimate (0.436), within the guard (0.75)
    r = run_command(dem + " run " + scene_file(s) + " --out " + (dir / "b.h5").string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("[warn]"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("held by 6 springs and spinning"), std::string::npos) << r.out;
    s["run"]["dt"] = 0.42 * critical;
    r = run_command(dem + " run " + scene_file(s) + " --out " + (dir / "c.h5").string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(r.out.find("[warn]"), std::string::npos) << r.out;
    s["run"]["dt"] = 0.74 * critical;  // the guard's default edge: 0.75
    EXPECT_EQ(
        run_command(dem + " run " + scene_file(s) + " --out " + (dir / "d.h5").string()).exit_code,
        0);
    s["run"]["dt"] = 0.76 * critical;
    r = run_command(dem + " run " + scene_file(s) + " --out " + (dir / "e.h5").string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("dt_safety 0.75"), std::string::npos) << r.out;
}

// "gouge_rotation": false. The small scene's spheres (apart, so only their own spin moves them)
// with the first one spinning: by default it keeps its spin; without gouge rotation the given
// spin is dropped and every spin stays exactly 0, through a restart too.
TEST_F(DemCli, WithoutGougeRotationNoSphereTurns) {
    json s = small_scene();
    s["particles"]["inline"][0][11] = 50.0;  // w_z of sphere 1
    s["run"]["steps"] = 2000;
    const std::string spun = (dir / "spun.h5").string();
    ASSERT_EQ(run_command(dem + " run " + scene_file(s) + " --out " + spun).exit_code, 0);
    EXPECT_DOUBLE_EQ(gouge::read_run_file(spun).sim.p.w.cwiseAbs().maxCoeff(), 50.0);
    s["gouge_rotation"] = false;
    const std::string still = (dir / "still.h5").string();
    ASSERT_EQ(
        run_command(dem + " run " + scene_file(s, "still.json") + " --out " + still).exit_code, 0);
    EXPECT_EQ(gouge::read_run_file(still).sim.p.w.cwiseAbs().maxCoeff(), 0.0);
    const std::string more = (dir / "more.h5").string();
    ASSERT_EQ(run_command(dem + " run --restart " + still + " --steps 200 --out " + more).exit_code,
              0);
    EXPECT_EQ(gouge::read_run_file(more).sim.p.w.cwiseAbs().maxCoeff(), 0.0);
    s["gouge_rotation"] = "no";
    const CommandResult bad = run_command(dem + " run " + scene_file(s, "bad.json") + " --out " +
                                          (dir / "bad.h5").string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.out.find("/gouge_rotation"), std::string::npos) << bad.out;
}
