// Blocks as rigid bodies: a boundary set that takes a whole block (HCP sheets and roughness layer)
// with "internal_forces": false. Its members move as one; the pairs and bonds between them are
// left out, which changes no free particle's force and the set's total force only by round-off
// (those forces cancel in it), and the choice survives a restart bit for bit.

#include "core/errors.hpp"
#include "io/drive_reader.hpp"
#include "io/run_file.hpp"
#include "io/scene_loader.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>

using namespace gouge;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string source = GOUGE_SOURCE_DIR;
const std::string smoke = source + "/campaigns/scenes/smoke.json";

// The smoke scene (consolidation at 40 MPa) with each block, roughness layer included, one set.
json whole_block_scene(bool internal_forces) {
    json scene = read_json_file(smoke);
    for (json& set : scene["boundary_sets"]) {
        const std::string block = set["name"] == "substrate_outer" ? "substrate" : "driver";
        set["select"] = {{"groups", {block + "_hcp", block + "_roughness"}}};
        set["internal_forces"] = internal_forces;
    }
    return scene;
}

LoadedScene load(const json& scene) {
    return load_scene(scene, "rigid_blocks.json", fs::path(smoke).parent_path().string());
}

bool is_member(const BoundarySet& s, Index i) {
    return std::binary_search(s.members.begin(), s.members.end(), i);
}

TEST(RigidBlocks, AWholeBlockSetHoldsNoPairOrBondWithinItAndMovesAsOne) {
    LoadedScene s = load(whole_block_scene(false));
    ASSERT_EQ(s.sim.sets.size(), 2u);
    ASSERT_GT(s.sim.bonds.size(), 0);  // the generator bonds the blocks
    s.sim.prepare();
    EXPECT_EQ(s.sim.bonds.size(), 0);  // every bond lies within a block
    const PairList& pl = s.sim.pairs;
    Index across = 0;
    for (Index k = 0; k < pl.pair_count(); ++k)
        for (const BoundarySet& set : s.sim.sets) {
            const bool oi = is_member(set, pl.owner[k]), oj = is_member(set, pl.partner[k]);
            EXPECT_FALSE(oi && oj) << "pair " << k << " lies within " << set.name;
            across += oi != oj ? 1 : 0;
        }
    EXPECT_GT(across, 0);  // the gouge still touches the roughness

    s.sim.advance(400);  // the servos move both blocks
    for (const BoundarySet& set : s.sim.sets) {
        const Vec3 moved = s.sim.p.x.col(set.members[0]) - set.x0.col(0);
        EXPECT_GT(moved.norm(), 0.0) << set.name;
        for (size_t k = 0; k < set.members.size(); ++k) {
            const Vec3 d = s.sim.p.x.col(set.members[k]) - set.x0.col(static_cast<Index>(k));
            EXPECT_LT((d - moved).norm(), 1e-12) << set.name << " member " << k;
        }
    }
}

TEST(RigidBlocks, LeavingTheInternalForcesOutChangesNoFreeParticleAndTheTotalsOnlyByRoundOff) {
    omp_set_num_threads(1);
    LoadedScene with = load(whole_block_scene(true));
    LoadedScene without = load(whole_block_scene(false));
    with.sim.prepare();
    without.sim.prepare();
    EXPECT_LT(without.sim.pairs.pair_count(), with.sim.pairs.pair_count());
    with.sim.advance(1);  // the forces of the first state (and one step on them)
    without.sim.advance(1);
    omp_set_num_threads(omp_get_num_procs());
    const Particles& a = with.sim.p;
    const Particles& b = without.sim.p;
    Index free_particles = 0;
    for (Index i = 0; i < a.size(); ++i) {
        if (a.inv_mass[i] == 0.0) continue;
        ++free_particles;
        ASSERT_EQ(std::memcmp(a.f.col(i).data(), b.f.col(i).data(), 3 * sizeof(double)), 0)
            << "particle " << i;
        ASSERT_EQ(std::memcmp(a.x.col(i).data(), b.x.col(i).data(), 3 * sizeof(double)), 0);
    }
    EXPECT_GT(free_particles, 100);
    for (size_t s = 0; s < with.sim.sets.size(); ++s) {
        const Vec3 fa = with.sim.sets[s].total_force(a), fb = without.sim.sets[s].total_force(b);
        EXPECT_LT((fa - fb).norm(), 1e-9 * fa.norm()) << with.sim.sets[s].name;
    }
}

TEST(RigidBlocks, TheChoiceIsKeptByACheckpointAndTheRestartIsBitForBit) {
    omp_set_num_threads(1);
    LoadedScene straight = load(whole_block_scene(false));
    straight.sim.prepare();
    straight.sim.advance(600);
    LoadedScene first = load(whole_block_scene(false));
    first.sim.prepare();
    first.sim.advance(300);
    const fs::path path = fs::temp_directory_path() / ("gouge_rigid_" + std::to_string(getpid()));
    write_run_file(path.string(), first.sim, first.scene, current_provenance(first.scene));
    RestoredRun restored = read_run_file(path.string());
    fs::remove(path);
    for (const BoundarySet& set : restored.sim.sets) EXPECT_FALSE(set.internal_forces);
    EXPECT_EQ(restored.sim.bonds.size(), 0);
    restored.sim.advance(300);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_EQ(std::memcmp(straight.sim.p.x.data(), restored.sim.p.x.data(),
                          sizeof(double) * 3 * static_cast<size_t>(straight.sim.p.size())),
              0);
    EXPECT_EQ(std::memcmp(straight.sim.p.v.data(), restored.sim.p.v.data(),
                          sizeof(double) * 3 * static_cast<size_t>(straight.sim.p.size())),
              0);
}

TEST(RigidBlocks, InternalForcesMustBeTrueOrFalse) {
    json scene = whole_block_scene(false);
    scene["boundary_sets"][0]["internal_forces"] = "no";
    try {
        load(scene);
        FAIL() << "accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/boundary_sets/0/internal_forces"), std::string::npos)
            << e.what();
    }
}

}  // namespace
