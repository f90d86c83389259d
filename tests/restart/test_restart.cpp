// Bit-exact restarts and forks: 2N steps straight == N steps, checkpoint, restart, N steps.

#include "core/errors.hpp"
#include "io/drive_reader.hpp"
#include "io/run_file.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>

using namespace gouge;
using namespace gouge::test;
namespace fs = std::filesystem;

namespace {

std::string temp_file(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("gouge_restart_" + std::to_string(getpid()));
    fs::create_directories(dir);
    return (dir / name).string();
}

void expect_same_run(const Simulation& a, const Simulation& b) {
    EXPECT_EQ(a.step, b.step);
    EXPECT_TRUE(bitwise_equal(a.p.x, b.p.x));
    EXPECT_TRUE(bitwise_equal(a.p.v, b.p.v));
    EXPECT_TRUE(bitwise_equal(a.p.w, b.p.w));
    EXPECT_TRUE(bitwise_equal(a.p.f, b.p.f));
    ASSERT_EQ(a.series.rows(), b.series.rows());
    for (size_t c = 0; c < a.series.columns.size(); ++c)
        EXPECT_EQ(std::memcmp(a.series.columns[c].data(), b.series.columns[c].data(),
                              sizeof(double) * a.series.rows()),
                  0)
            << "series " << a.series.names[c];
    ASSERT_EQ(a.pairs.pair_count(), b.pairs.pair_count());
    for (Index k = 0; k < a.pairs.pair_count(); ++k) {
        ASSERT_TRUE(a.pairs.history[k].spring == b.pairs.history[k].spring);
        ASSERT_EQ(a.pairs.history[k].sliding, b.pairs.history[k].sliding);
    }
}

struct Case {
    Integrator integrator;
    int writer_threads, reader_threads;
};

class Restart : public ::testing::TestWithParam<Case> {};

TEST_P(Restart, TwoNStepsEqualNStepsCheckpointRestartNSteps) {
    const Case c = GetParam();
    const int n = 600;
    omp_set_num_threads(c.writer_threads);
    Simulation straight = sheared_packing();
    straight.integrator = c.integrator;
    straight.prepare();
    straight.advance(2 * n);

    Simulation first = sheared_packing();
    first.integrator = c.integrator;
    first.prepare();
    first.advance(n);
    const std::string path = temp_file("half.h5");
    write_run_file(path, first, nlohmann::json{{"test", "restart"}}, current_provenance({}));
    omp_set_num_threads(c.reader_threads);
    RestoredRun restored = read_run_file(path);
    restored.sim.advance(n);
    omp_set_num_threads(omp_get_num_procs());

    EXPECT_GT(straight.series.column("sticking").back(), 20);  // history is in play
    EXPECT_GT(straight.pairs.builds, 2);                       // and the list was rebuilt
    expect_same_run(straight, restored.sim);
}

INSTANTIATE_TEST_SUITE_P(IntegratorsAndThreads, Restart,
                         ::testing::Values(Case{Integrator::symplectic_euler, 1, 1},
                                           Case{Integrator::symplectic_euler, 2, 2},
                                           Case{Integrator::symplectic_euler, 2, 1},
                                           Case{Integrator::velocity_verlet, 1, 2},
                                           Case{Integrator::velocity_verlet, 2, 2}));

// A tethered plate under load (ESyS-Particle's driving sheet): the members are free particles
// on springs, the anchors placed from their positions every step, so a restart continues bit for
// bit, on one thread or two.
TEST(Restart, ATetheredPlateUnderLoadContinuesBitForBit) {
    auto tethered = [] {
        Simulation s = sheared_packing();
        BoundarySet& top = s.sets[0];
        top.tether = 1e6;
        attach(top, s.p);  // the members become free
        Servo servo;
        servo.load = 20.0 * s.observe.area;
        servo.push = -1.0;
        top.axis[1].servo = servo;
        s.prepare();
        return s;
    };
    const int n = 500;
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        Simulation straight = tethered();
        straight.advance(2 * n);
        Simulation first = tethered();
        first.advance(n);
        const std::string path = temp_file("tethered.h5");
        write_run_file(path, first, nlohmann::json::object(), current_provenance({}));
        RestoredRun restored = read_run_file(path);
        EXPECT_EQ(restored.sim.sets[0].tether, 1e6);
        EXPECT_GT(restored.sim.p.inv_mass[restored.sim.sets[0].members.front()], 0.0);
        restored.sim.advance(n);
        expect_same_run(straight, restored.sim);
        // the plate carries the load at every sample
        for (double sigma : straight.series.column("normal_stress"))
            ASSERT_NEAR(sigma, 20.0, 1e-8 * 20.0);
    }
    omp_set_num_threads(omp_get_num_procs());
}

// The skin is a speed setting: the list holds more or fewer pairs that do not touch and is
// rebuilt more or less often, but every touching pair is in it and each particle sums its
// touching pairs in one order, so the run is the same bit for bit, also when the skin changes
// at a restart and on two threads (whose shares of the list then differ).
TEST(Skin, AnySkinGivesTheSameBitsAndOnlyTheListChanges) {
    const int n = 1200;
    for (const int threads : {1, 2}) {
        omp_set_num_threads(threads);
        Simulation base = sheared_packing();
        base.prepare();
        base.advance(n);
        EXPECT_GT(base.series.column("sticking").back(), 20);  // history is in play
        for (const double skin : {0.02, 0.35}) {
            Simulation other = sheared_packing();
            other.set_skin(skin);
            other.prepare();
            other.advance(n);
            EXPECT_TRUE(bitwise_equal(base.p.x, other.p.x)) << skin << " on " << threads;
            EXPECT_TRUE(bitwise_equal(base.p.v, other.p.v)) << skin;
            EXPECT_TRUE(bitwise_equal(base.p.w, other.p.w)) << skin;
            EXPECT_TRUE(bitwise_equal(base.p.f, other.p.f)) << skin;
            for (size_t c = 0; c < base.series.columns.size(); ++c)
                EXPECT_EQ(std::memcmp(base.series.columns[c].data(), other.series.columns[c].data(),
                                      sizeof(double) * base.series.rows()),
                          0)
                    << base.series.names[c] << " at skin " << skin;
            // ... while the list is another one.
            EXPECT_NE(other.pairs.pair_count(), base.pairs.pair_count()) << skin;
            EXPECT_NE(other.pairs.builds, base.pairs.builds) << skin;
        }
        // Changed at a restart: the list is rebuilt at once with the new skin.
        Simulation first = sheared_packing();
        first.prepare();
        first.advance(n / 2);
        const std::string path = temp_file("skin.h5");
        write_run_file(path, first, nlohmann::json{{"test", "skin"}}, current_provenance({}));
        RestoredRun restored = read_run_file(path);
        const Index listed = restored.sim.pairs.pair_count();
        restored.sim.set_skin(0.02);
        EXPECT_LT(restored.sim.pairs.pair_count(), listed);
        EXPECT_EQ(restored.sim.pairs.skin, 0.02);
        restored.sim.advance(n / 2);
        EXPECT_TRUE(bitwise_equal(base.p.x, restored.sim.p.x)) << threads;
        EXPECT_TRUE(bitwise_equal(base.p.v, restored.sim.p.v));
        EXPECT_TRUE(bitwise_equal(base.p.w, restored.sim.p.w));
    }
    omp_set_num_threads(omp_get_num_procs());
}

// The parent of a fork: a sheared packing checkpointed to `path` after 300 steps, then advanced
// `after` more.
Simulation parent_of_fork(const std::string& path, int after) {
    Simulation parent = sheared_packing();
    parent.prepare();
    parent.advance(300);
    write_run_file(path, parent, nlohmann::json::object(), current_provenance({}));
    parent.advance(after);
    return parent;
}

TEST(Fork, AmplitudeZeroReproducesTheParentBitForBit) {
    const std::string path = temp_file("fork.h5");
    Simulation parent = parent_of_fork(path, 500);

    RestoredRun fork = read_run_file(path);
    Vibration v;
    v.amplitude = 0.0;
    v.t_prime = fork.sim.time() + 0.01;
    fork.sim.sets[1].axis[1].vibration = v;
    fork.sim.advance(500);
    expect_same_run(parent, fork.sim);
}

TEST(Fork, NonzeroAmplitudeStartsFromTheParentAndAppliesTheDrive) {
    const std::string path = temp_file("fork2.h5");
    Simulation parent = parent_of_fork(path, 0);

    RestoredRun fork = read_run_file(path);
    EXPECT_TRUE(bitwise_equal(fork.sim.p.x, parent.p.x));
    Vibration v;
    v.amplitude = 1e-3;
    v.frequency = 50;
    v.tau = 0.002;
    v.duration = 0.004;
    v.t_prime = fork.sim.time() + 0.008;
    BoundarySet& bottom = fork.sim.sets[1];
    bottom.axis[1].vibration = v;
    const Index member = bottom.members.front();
    const double y0 = bottom.x0(1, 0);
    double peak = 0;
    for (int k = 0; k < 300; ++k) {
        fork.sim.advance(1);
        const double u = v.displacement(fork.sim.time());
        ASSERT_NEAR(fork.sim.p.x(1, member) - y0, u, 1e-15);
        peak = std::max(peak, std::abs(u));
    }
    EXPECT_GT(peak, 1e-4);
}

// The campaign's twins: a drive patch with amplitude 0 leaves the fork bit for bit on its parent's
// path; the same patch with a nudge of 1e-12 L0 starts a different run (that stays close at first).
TEST(Fork, AZeroAmplitudePatchEqualsTheParentAndANudgedOneIsATwin) {
    omp_set_num_threads(
        1);  // the bits do not depend on it (Restart.*), the time does on a busy host
    const std::string path = temp_file("twin.h5");
    Simulation parent = parent_of_fork(path, 400);

    nlohmann::json patch = {
        {"boundary_sets",
         {{{"name", "bottom"}, {"y", {{"vibration", {{"amplitude", 0.0}, {"t_prime", 0.05}}}}}}}}};
    RestoredRun control = read_run_file(path);
    apply_drive_patch(control.sim, patch, "patch");
    control.sim.advance(400);
    expect_same_run(parent, control.sim);

    for (const char* who : {"first_gouge", "loaded_gouge"}) {
        patch["nudge"] = {{"particle", who}, {"dx", 1e-12}};
        RestoredRun twin = read_run_file(path);
        const Mat3X before = twin.sim.p.x;
        apply_drive_patch(twin.sim, patch, "patch");
        const Mat3X moved = twin.sim.p.x - before;
        EXPECT_NEAR(moved.cwiseAbs().sum(), 1e-12, 1e-14) << who;  // one particle, in X only
        Index nudged = 0;
        moved.row(0).cwiseAbs().maxCoeff(&nudged);
        EXPECT_EQ(twin.sim.p.group[nudged].kind, Kind::gouge) << who;
        if (std::string(who) == "loaded_gouge") {
            for (Index i = 0; i < twin.sim.p.size(); ++i) {
                if (twin.sim.p.group[i].kind == Kind::gouge && twin.sim.p.inv_mass[i] > 0) {
                    ASSERT_LE(twin.sim.p.f.col(i).norm(), twin.sim.p.f.col(nudged).norm());
                }
            }
            // in contact: its neighbours feel the nudge at the next evaluation
            RestoredRun same = read_run_file(path);
            apply_drive_patch(same.sim, {{"boundary_sets", patch["boundary_sets"]}}, "patch");
            same.sim.advance(1);
            twin.sim.advance(1);
            Index touched = 0;
            for (Index i = 0; i < twin.sim.p.size(); ++i)
                touched += i != nudged && twin.sim.p.f.col(i) != same.sim.p.f.col(i);
            EXPECT_GT(touched, 0);
            twin.sim.advance(399);
        } else {
            twin.sim.advance(400);
        }
        EXPECT_FALSE(bitwise_equal(parent.p.x, twin.sim.p.x)) << who;
        EXPECT_LT((parent.p.x - twin.sim.p.x).cwiseAbs().maxCoeff(), 1e-6) << who;
    }
    omp_set_num_threads(omp_get_num_procs());
}

// A drive patch can tether a set that was placed rigidly until then (how the cross-code check
// gives gouge ESyS-Particle's driving sheet): its members stay where they are and become free,
// and its servo carries the load from the first step.
TEST(Fork, APatchTethersARigidSetWhereItStands) {
    const std::string path = temp_file("tether_patch.h5");
    parent_of_fork(path, 0);
    RestoredRun fork = read_run_file(path);
    const Mat3X before = fork.sim.p.x;
    const nlohmann::json patch = {{"boundary_sets",
                                   {{{"name", "top"},
                                     {"tether", 1e6},
                                     {"x", {{"velocity", 0.5}}},
                                     {"y", {{"servo", {{"stress", 20.0}, {"push", "-"}}}}}}}}};
    apply_drive_patch(fork.sim, patch, "patch.json");
    const BoundarySet& top = fork.sim.sets[0];
    EXPECT_TRUE(bitwise_equal(fork.sim.p.x, before));
    for (size_t k = 0; k < top.members.size(); ++k) {
        const Index i = top.members[k];
        ASSERT_EQ(fork.sim.p.inv_mass[i], 1.0 / fork.sim.p.mass[i]);
        ASSERT_TRUE(top.x0.col(static_cast<Index>(k)) == fork.sim.p.x.col(i));
    }
    const std::size_t had = fork.sim.series.rows();
    fork.sim.advance(200);
    const auto& sigma = fork.sim.series.column("normal_stress");
    for (std::size_t r = had; r < sigma.size(); ++r) ASSERT_NEAR(sigma[r], 20.0, 1e-8 * 20.0);
}

TEST(Fork, ATetheredServoWithAGainOrARigidBodyTetherIsRefused) {
    const nlohmann::json gain = {
        {"boundary_sets",
         {{{"name", "top"},
           {"tether", 1e6},
           {"y", {{"servo", {{"stress", 20.0}, {"push", "-"}, {"gain", 1e-6}}}}}}}}};
    const nlohmann::json rigid = {{"boundary_sets", {{{"name", "top"}, {"tether", 1e6}}}}};
    for (const auto& [patch, where] : {std::pair{gain, "/boundary_sets/0/y/servo/gain"},
                                       std::pair{rigid, "/boundary_sets/0/tether"}}) {
        Simulation sim = sheared_packing();
        sim.sets[0].internal_forces = patch == rigid ? false : true;
        sim.prepare();
        try {
            apply_drive_patch(sim, patch, "patch.json");
            ADD_FAILURE() << patch.dump();
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(std::string("patch.json: ") + where),
                      std::string::npos)
                << e.what();
        }
    }
}

TEST(Fork, ANudgeOfAPrescribedOrMissingParticleIsRefused) {
    Simulation sim = sheared_packing();
    sim.prepare();
    const Id prescribed = sim.p.id[sim.sets[1].members.front()];
    for (const nlohmann::json& nudge : {nlohmann::json{{"particle", prescribed}, {"dx", 1e-12}},
                                        nlohmann::json{{"particle", 1 << 30}, {"dx", 1e-12}},
                                        nlohmann::json{{"particle", "first_gouge"}}}) {
        try {
            apply_drive_patch(sim, {{"nudge", nudge}}, "patch.json");
            ADD_FAILURE() << nudge.dump();
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("patch.json: /nudge"), std::string::npos)
                << e.what();
        }
    }
}

}  // namespace
