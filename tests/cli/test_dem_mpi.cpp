// `dem run` under mpirun: one run spread over ranks gives the one-process run file, a checkpoint
// written at one rank count continues at another bit for bit, and errors and stops reach the
// user from every rank. These tests need mpirun (Debian's openmpi-bin): without it they fail.

#include "io/run_file.hpp"
#include "support/command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

using namespace gouge;
using namespace gouge::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string dem = std::string(GOUGE_BINARY_DIR) + "/bin/dem";

// Under the sanitizers LeakSanitizer is off for the ranks: Open MPI's plugins keep allocations
// until exit from libraries it has unloaded by then (tests/CMakeLists.txt, the mpi tier).
std::string mpirun(int ranks) {
    return "OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 "
           "mpirun --allow-run-as-root --oversubscribe -np " +
           std::to_string(ranks) + " ";
}

bool same_bits(const Mat3X& a, const Mat3X& b) {
    return a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * 3 * static_cast<size_t>(a.cols())) == 0;
}

// Two run files hold the same run: state, forces, contact history, build positions, sets, series.
void expect_same_run_file(const std::string& a, const std::string& b) {
    const RestoredRun x = read_run_file(a), y = read_run_file(b);
    EXPECT_EQ(x.sim.step, y.sim.step);
    EXPECT_TRUE(same_bits(x.sim.p.x, y.sim.p.x)) << a << " " << b;
    EXPECT_TRUE(same_bits(x.sim.p.v, y.sim.p.v));
    EXPECT_TRUE(same_bits(x.sim.p.w, y.sim.p.w));
    EXPECT_TRUE(same_bits(x.sim.p.f, y.sim.p.f));
    EXPECT_TRUE(same_bits(x.sim.p.torque, y.sim.p.torque));
    EXPECT_TRUE(same_bits(x.sim.pairs.x_at_build, y.sim.pairs.x_at_build));
    EXPECT_EQ(x.sim.pairs.builds, y.sim.pairs.builds);
    ASSERT_EQ(x.sim.pairs.pair_count(), y.sim.pairs.pair_count());
    for (Index k = 0; k < x.sim.pairs.pair_count(); ++k) {
        const ShearHistory &p = x.sim.pairs.history[static_cast<size_t>(k)],
                           &q = y.sim.pairs.history[static_cast<size_t>(k)];
        ASSERT_TRUE(std::memcmp(p.spring.data(), q.spring.data(), 3 * sizeof(double)) == 0 &&
                    p.sliding == q.sliding)
            << "pair " << k;
    }
    ASSERT_EQ(x.sim.sets.size(), y.sim.sets.size());
    for (size_t s = 0; s < x.sim.sets.size(); ++s)
        EXPECT_TRUE(x.sim.sets[s].offset(x.sim.time()) == y.sim.sets[s].offset(y.sim.time()));
    ASSERT_EQ(x.sim.series.columns.size(), y.sim.series.columns.size());
    for (size_t c = 0; c < x.sim.series.columns.size(); ++c) {
        const auto &u = x.sim.series.columns[c], &v = y.sim.series.columns[c];
        ASSERT_EQ(u.size(), v.size());
        EXPECT_EQ(std::memcmp(u.data(), v.data(), u.size() * sizeof(double)), 0)
            << x.sim.series.names[c];
    }
}

class DemMpi : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_EQ(run_command("command -v mpirun").exit_code, 0)
            << "mpirun not found: install the Debian package openmpi-bin";
        dir = scratch_dir("dem_mpi");
        // The smoke scene (bonded blocks held by servos, 478 particles, 12 L0 long: up to 5
        // ranks), with friction so that contacts slip and stick, and no settle rule.
        std::ifstream in(std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json");
        json doc = json::parse(in);
        for (auto& m : doc["materials"])
            if (m["law"] == "hooke_cundall_strack") m["mu_static"] = m["mu_dynamic"] = 0.5;
        doc["run"].erase("settle");
        scene = (dir / "smoke.json").string();
        write_text(scene, doc.dump(1));
    }
    std::string file(const std::string& name) const { return (dir / name).string(); }
    fs::path dir;
    std::string scene;
};

}  // namespace

TEST_F(DemMpi, TwoRanksWriteTheOneProcessRunFile_AndItsCheckpointContinuesAtThreeRanks) {
    const std::string one = file("one.h5"), two = file("two.h5"), three = file("three.h5"),
                      whole = file("whole.h5");
    CommandResult r = run_command(dem + " run " + scene + " --steps 3000 --out " + one);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    r = run_command(mpirun(2) + dem + " run " + scene + " --steps 3000 --out " + two);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("spread over 2 ranks"), std::string::npos) << r.out;
    expect_same_run_file(one, two);
    r = run_command(mpirun(3) + dem + " run --restart " + two + " --steps 2000 --out " + three);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    r = run_command(dem + " run " + scene + " --steps 5000 --out " + whole);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    expect_same_run_file(whole, three);
}

// A fork: a checkpoint continued with a drive patch that vibrates the substrate, already well
// under way at the fork (a quarter period before t', at 47 % of its envelope). The whole run moves
// the vibrated members at its first step, not when the patch is applied; so must every rank (a
// rank's part is not placed again when it is split).
TEST_F(DemMpi, AForkThatVibratesASetGivesTheOneProcessRunFileAtTwoRanks) {
    const std::string base = file("base.h5"), one = file("fork1.h5"), two = file("fork2.h5");
    CommandResult r = run_command(dem + " run " + scene + " --steps 1000 --out " + base);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const double t_fork = 1000 * 1.5e-5;
    const json patch = {{"boundary_sets",
                         {{{"name", "substrate_outer"},
                           {"y",
                            {{"vibration",
                              {{"amplitude", 1e-4},
                               {"frequency", 1000},
                               {"tau", 0.01},
                               {"duration", 0.02},
                               {"t_prime", t_fork + 0.00025}}}}}}}},
                        {"dense_windows", {{t_fork, t_fork + 0.03}}}};
    write_text(file("patch.json"), patch.dump());
    const std::string fork =
        " run --restart " + base + " --drive " + file("patch.json") + " --steps 1500 --out ";
    r = run_command(dem + fork + one);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    r = run_command(mpirun(2) + dem + fork + two);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    expect_same_run_file(one, two);
}

TEST_F(DemMpi, MoreRanksThanSlabsIsOneLineOfBadInputBeforeAnyWork) {
    const CommandResult r =
        run_command(mpirun(6) + dem + " run " + scene + " --steps 10 --out " + file("x.h5"));
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.out.find("error: 6 ranks need slabs at least one halo wide"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("at most 5 ranks"), std::string::npos) << r.out;
    size_t lines = 0;  // rank 0 alone says it
    for (size_t at = r.out.find("error:"); at != std::string::npos;
         at = r.out.find("error:", at + 1))
        ++lines;
    EXPECT_EQ(lines, 1u) << r.out;
    EXPECT_FALSE(fs::exists(file("x.h5")));
}

TEST_F(DemMpi, ABlowUpOnOneRankStopsEveryRankAndNamesTheParticle) {
    json doc = json::parse(std::ifstream(scene));
    doc["run"]["dt"] = 3e-4;  // far past the stable step
    write_text(scene, doc.dump(1));
    const CommandResult r = run_command(mpirun(2) + dem + " run " + scene +
                                        " --force --steps 4000 --out " + file("b.h5"));
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("blow-up at step"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("particle id"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(file("b.h5")));
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp");
}

TEST_F(DemMpi, AStopSignalUnderMpirunStopsEveryRankBetweenTwoSteps) {
    json doc = json::parse(std::ifstream(scene));
    doc["run"]["steps"] = 50000000;  // far longer than the test waits
    write_text(scene, doc.dump(1));
    const std::string out = file("stopped.h5"), first = file("stopped_");
    const CommandResult r = run_command(
        "timeout -s KILL 120 sh -c '" + mpirun(2) + dem + " run " + scene + " --out " + out +
        " --checkpoint-at 0.003 & p=$!; i=0; until ls " + first +
        "*.h5 >/dev/null 2>&1 || [ $i -ge 1200 ]; do sleep 0.05; i=$((i+1)); done; kill -TERM "
        "$p; wait $p'");
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("stopped by SIGTERM"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
    int checkpoints = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        EXPECT_NE(e.path().extension(), ".tmp") << e.path();
        if (e.path().filename().string().rfind("stopped_", 0) == 0 &&
            e.path().extension() == ".h5") {
            ++checkpoints;
            EXPECT_EQ(run_command(dem + " inspect " + e.path().string()).exit_code, 0);
        }
    }
    EXPECT_EQ(checkpoints, 1);
}
