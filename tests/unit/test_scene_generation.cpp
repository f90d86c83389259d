// The paper's geometry generator: deterministic per seed, no overlaps, radius ranges filled, the
// HCP geometry exact, every roughness particle held by bonds, outer sheets selectable.

#include "contact/bonds.hpp"
#include "core/errors.hpp"
#include "io/drive_reader.hpp"
#include "io/scene_loader.hpp"
#include "scene/sheared_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <optional>

using namespace gouge;

namespace {

ShearedLayerSpec small_spec(std::uint64_t seed = 3) {
    ShearedLayerSpec s;
    s.lx = 20;
    s.gouge_thickness = 5;
    s.seed = seed;
    return s;
}

TEST(ShearedLayer, IsDeterministicPerSeed) {
    const Particles a = generate_sheared_layer(small_spec(3), nullptr);
    const Particles b = generate_sheared_layer(small_spec(3), nullptr);
    const Particles c = generate_sheared_layer(small_spec(4), nullptr);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * 3 * a.size()), 0);
    EXPECT_EQ(std::memcmp(a.radius.data(), b.radius.data(), sizeof(double) * a.size()), 0);
    EXPECT_TRUE(a.size() != c.size() || a.x != c.x);
}

TEST(ShearedLayer, HasNoOverlapsAndFillsTheRadiusRanges) {
    ShearedLayerReport rep;
    const ShearedLayerSpec spec = small_spec();
    const Particles p = generate_sheared_layer(spec, &rep);
    PairList list;
    build_pair_list(p, p.x, Box{true, spec.lx}, 0.0, PairExclusions{}, PairList{}, list);
    double worst = 0;
    for (Index i = 0; i < p.size(); ++i)
        for (Index k = list.owner_begin(i); k < list.owner_end(i); ++k) {
            const Index j = list.partner[k];
            Vec3 d = p.x.col(j) - p.x.col(i);
            d[0] += list.shift_x[k];
            worst = std::max(worst, p.radius[i] + p.radius[j] - d.norm());
        }
    EXPECT_LT(worst, 1e-8);
    for (Index i = 0; i < p.size(); ++i) {  // inside the Z walls
        EXPECT_GE(p.x(2, i) - p.radius[i], -1e-9);
        EXPECT_LE(p.x(2, i) + p.radius[i], spec.lz + 1e-9);
    }
    EXPECT_GT(rep.gouge, 500u);
    EXPECT_LT(rep.gouge_psd.rmin, 0.37);
    EXPECT_GT(rep.gouge_psd.rmax, 0.53);
    EXPECT_GE(rep.gouge_psd.rmin, spec.gouge_rmin);
    EXPECT_LE(rep.gouge_psd.rmax, spec.gouge_rmax);
    EXPECT_LT(rep.roughness_psd.rmin, 0.35);
    EXPECT_GT(rep.roughness_psd.rmax, 0.9);
    for (size_t c : rep.gouge_psd.counts) EXPECT_GT(c, 0u);  // every bin of the range is used
}

TEST(ShearedLayer, HcpSheetsAreExact_35ARow_ThreeRowsAcrossLz) {
    ShearedLayerSpec spec;  // the paper's Lx = 70
    spec.gouge_thickness = 2;
    ShearedLayerReport rep;
    const Particles p = generate_sheared_layer(spec, &rep);
    std::map<std::pair<long, long>, int> rows;  // (sheet y, row z) -> count, substrate
    for (Index i = 0; i < p.size(); ++i) {
        if (!(p.group[i] == Group{Kind::hcp, Block::substrate})) continue;
        EXPECT_DOUBLE_EQ(p.radius[i], 1.0);
        ++rows[{std::lround(p.x(1, i) * 1000), std::lround(p.x(2, i) * 1000)}];
    }
    // Sheets A (3 rows) B (2 rows) A (3 rows): 8 rows of 35.
    ASSERT_EQ(rows.size(), 8u);
    for (const auto& [key, count] : rows) EXPECT_EQ(count, 35);
    EXPECT_EQ(rep.hcp, 2u * 8u * 35u);
    // Sheet spacing 2 sqrt(2/3), rows sqrt(3) apart, bottom row touching the wall.
    std::vector<long> ys;
    for (const auto& [key, count] : rows)
        if (ys.empty() || ys.back() != key.first) ys.push_back(key.first);
    ASSERT_EQ(ys.size(), 3u);
    EXPECT_NEAR((ys[1] - ys[0]) / 1000.0, 2 * std::sqrt(2.0 / 3.0), 1e-3);
    // Every HCP neighbour pair is exactly touching: bonds at tolerance 1e-9 find them.
    const Bonds bonds = make_bonds(p, Box{true, spec.lx}, 1e-9, 1.0);
    std::vector<int> count(p.size(), 0);
    for (Index b = 0; b < bonds.size(); ++b) ++count[bonds.i[b]], ++count[bonds.j[b]];
    for (Index i = 0; i < p.size(); ++i) {
        if (p.group[i].kind != Kind::roughness) continue;
        const bool wall =
            p.x(2, i) - p.radius[i] < 1e-6 || p.x(2, i) + p.radius[i] > spec.lz - 1e-6;
        EXPECT_GE(count[i] + (wall ? 1 : 0), 3) << "roughness particle " << p.id[i];
    }
}

TEST(ShearedLayer, OuterSheetsAreSelectableBoundarySets) {
    const nlohmann::json scene = nlohmann::json::parse(R"({
      "particles": {"generate": {"lx": 20, "gouge_thickness": 3, "seed": 2}},
      "box": {"periodic_x": true, "lx": 20},
      "materials": [
        {"between": ["gouge", "gouge"], "law": "hooke_cundall_strack", "kn": 5.954e7, "ks": 5.954e7, "mu_static": 0.4, "mu_dynamic": 0.4},
        {"between": ["gouge", "hcp"], "law": "hooke_cundall_strack", "kn": 5.954e7, "ks": 5.954e7, "mu_static": 0.7, "mu_dynamic": 0.7},
        {"between": ["gouge", "roughness"], "law": "hooke_cundall_strack", "kn": 5.954e7, "ks": 5.954e7, "mu_static": 0.7, "mu_dynamic": 0.7},
        {"between": ["hcp", "hcp"], "law": "elastic_repulsion", "k": 2.9775e7},
        {"between": ["hcp", "roughness"], "law": "elastic_repulsion", "k": 2.9775e7},
        {"between": ["roughness", "roughness"], "law": "elastic_repulsion", "k": 2.9775e7}],
      "bonds": {"tolerance": 1e-6, "stiffness": 2.9775e7},
      "boundary_sets": [
        {"name": "substrate_outer", "select": {"groups": ["substrate_hcp"], "outermost": "bottom"}},
        {"name": "driver_outer", "select": {"groups": ["driver_hcp"], "outermost": "top"}}]})");
    const LoadedScene s = load_scene(scene, "test", ".");
    ASSERT_EQ(s.sim.sets.size(), 2u);
    EXPECT_EQ(s.sim.sets[0].members.size(), 30u);  // 3 rows of 10 (Lx = 20)
    EXPECT_EQ(s.sim.sets[1].members.size(), 30u);
    for (Index i : s.sim.sets[0].members) EXPECT_NEAR(s.sim.p.x(1, i), 1.0, 1e-9);
    EXPECT_GT(s.sim.bonds.size(), 100);
}

// ESyS-Particle's default mass convention: m = rho r^3 (no 4/3 pi), I = (2/5) m r^2; the
// default is m = rho (4/3) pi r^3. Local damping is read from the scene and a drive patch, a
// material's restitution from its entry.
TEST(SceneOptions, MassConventionLocalDampingAndRestitution) {
    nlohmann::json scene = nlohmann::json::parse(R"({
      "particles": {"inline": [[1, 0, 0, 0, 0.5, 0], [2, 2, 0, 0, 0.4, 0]]},
      "density": 2.0,
      "materials": [{"between": ["gouge", "gouge"], "law": "hooke_cundall_strack",
                     "kn": 1e5, "ks": 1e5, "mu_static": 0.4, "mu_dynamic": 0.4}]})");
    const LoadedScene plain = load_scene(scene, "test", ".");
    EXPECT_DOUBLE_EQ(plain.sim.p.mass[0], 2.0 * 4.0 / 3.0 * std::numbers::pi * 0.125);
    EXPECT_EQ(plain.sim.ff.local_damping, 0.0);
    scene["mass"] = "r3";
    scene["local_damping"] = 0.7;
    const LoadedScene esys = load_scene(scene, "test", ".");
    EXPECT_DOUBLE_EQ(esys.sim.p.mass[0], 2.0 * 0.125);
    EXPECT_DOUBLE_EQ(esys.sim.p.mass[1], 2.0 * 0.064);
    EXPECT_DOUBLE_EQ(esys.sim.p.inv_inertia[1], 1.0 / (0.4 * 2.0 * 0.064 * 0.16));
    EXPECT_EQ(esys.sim.ff.local_damping, 0.7);

    Simulation sim = esys.sim;
    apply_drive_patch(sim, nlohmann::json{{"local_damping", 0.1}}, "patch");
    EXPECT_EQ(sim.ff.local_damping, 0.1);
    apply_drive_patch(sim, nlohmann::json{{"damping", 0.5}}, "patch");
    EXPECT_EQ(sim.ff.local_damping, 0.1);  // kept when the patch does not say

    scene["materials"][0]["restitution"] = 0.6;
    EXPECT_EQ(load_scene(scene, "test", ".").sim.ff.material[0].restitution, 0.6);
    for (const double e : {0.0, 1.5}) {
        nlohmann::json bad = scene;
        bad["materials"][0]["restitution"] = e;
        EXPECT_THROW(load_scene(bad, "test", "."), ConfigError) << e;
    }
    for (const auto& [key, value] : std::vector<std::pair<std::string, nlohmann::json>>{
             {"mass", "r2"}, {"local_damping", 1.0}, {"local_damping", -0.1}}) {
        nlohmann::json bad = scene;
        bad[key] = value;
        EXPECT_THROW(load_scene(bad, "test", "."), ConfigError) << key << " " << value;
    }
    EXPECT_THROW(apply_drive_patch(sim, nlohmann::json{{"local_damping", 2}}, "patch"),
                 ConfigError);
}

// The stress area: /observe/area when given, else box.lx times the gap of the two Z walls, else
// none; the loaded simulation measures σn over the same area (1 when the scene gives none).
TEST(SceneOptions, TheStressAreaIsTheObservedOneElseTheBoxLengthTimesTheWallGap) {
    nlohmann::json scene = nlohmann::json::parse(R"({
      "particles": {"inline": [[1, 1, 0, 1, 0.5, 0], [2, 3, 0, 1, 0.4, 0]]},
      "box": {"lx": 8},
      "walls": [{"axis": "z", "position": -0.5, "side": "+", "stiffness": 1e5},
                {"axis": "y", "position": -3.0, "side": "+", "stiffness": 1e5},
                {"axis": "z", "position": 2.0, "side": "-", "stiffness": 1e5}],
      "materials": [{"between": ["gouge", "gouge"], "law": "hooke_cundall_strack",
                     "kn": 1e5, "ks": 1e5, "mu_static": 0.4, "mu_dynamic": 0.4}]})");
    EXPECT_EQ(scene_stress_area(scene), std::optional<double>(20.0));  // 8 x (2 - -0.5)
    EXPECT_EQ(load_scene(scene, "test", ".").sim.observe.area, 20.0);
    scene["observe"] = {{"area", 7.5}};
    EXPECT_EQ(scene_stress_area(scene), std::optional<double>(7.5));
    EXPECT_EQ(load_scene(scene, "test", ".").sim.observe.area, 7.5);
    scene["observe"] = {{"area", -1.0}};
    EXPECT_THROW(load_scene(scene, "test", "."), ConfigError);
    scene.erase("observe");
    scene["walls"].erase(2);  // one Z wall: no gap
    EXPECT_EQ(scene_stress_area(scene), std::nullopt);
    EXPECT_EQ(load_scene(scene, "test", ".").sim.observe.area, 1.0);
    EXPECT_EQ(scene_stress_area(nlohmann::json::array()), std::nullopt);
}

}  // namespace

// The cost guard's estimate (io/cost_guard.hpp) is an upper estimate of what is generated, and
// not a wild one: within 1x-1.6x of the real count for the smoke-sized and the paper-sized layer.
TEST(ShearedLayer, TheEstimatedCountBoundsTheGeneratedOneFromAbove) {
    for (const double lx : {12.0, 70.0}) {
        ShearedLayerSpec spec;
        spec.lx = lx;
        spec.gouge_thickness = lx == 12.0 ? 2.0 : 10.0;
        const double estimate = estimated_particle_count(spec);
        const double real = static_cast<double>(generate_sheared_layer(spec, nullptr).size());
        EXPECT_GE(estimate, real) << lx;
        EXPECT_LE(estimate, 1.6 * real) << lx;
    }
}
