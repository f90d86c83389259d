// Campaign files that name a base: {"base": FILE, ...} is FILE with the other keys merged in (a
// JSON merge patch), its scene inlined first so that one scene key can change. The fidelity
// ladder (campaigns/fidelity) is written this way.

#include "campaign/spec.hpp"
#include "core/errors.hpp"
#include "support/command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

using namespace gouge;
using namespace gouge::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string source = GOUGE_SOURCE_DIR;
const std::string smoke = source + "/campaigns/smoke.json";

// The message of the ConfigError that reading `file` throws ("" if none).
std::string refusal(const fs::path& file) {
    try {
        campaign::read_spec(file.string());
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(CampaignBase, AVariantThatChangesNothingIsTheSameStudy) {
    const fs::path dir = scratch_dir("base_same");
    write_text(dir / "same.json", json{{"base", smoke}}.dump());
    const campaign::Spec a = campaign::read_spec(smoke);
    const campaign::Spec b = campaign::read_spec((dir / "same.json").string());
    EXPECT_EQ(a.canonical, b.canonical);  // the same hash: the same campaign folder
    EXPECT_EQ(a.scene_folder, b.scene_folder);
    EXPECT_FALSE(b.canonical.contains("base"));
    fs::remove_all(dir);
}

TEST(CampaignBase, TheVariantsKeysAndOneSceneKeyAreMergedIntoTheBase) {
    const fs::path dir = scratch_dir("base_merge");
    fs::create_directories(dir / "rungs");
    // Relative to the variant's own folder; a null removes a key; a list replaces.
    const json patch = {{"base", fs::relative(smoke, dir / "rungs").string()},
                        {"name", "smoke_dt"},
                        {"amplitudes", {2e-6}},
                        {"twins", nullptr},
                        {"scene", {{"run", {{"dt", 1e-5}}}}}};
    write_text(dir / "rungs" / "dt.json", patch.dump());
    const campaign::Spec base = campaign::read_spec(smoke);
    const campaign::Spec v = campaign::read_spec((dir / "rungs" / "dt.json").string());
    EXPECT_EQ(v.name, "smoke_dt");
    EXPECT_EQ(v.amplitudes, (std::vector<double>{0.0, 2e-6}));
    EXPECT_EQ(v.twins, 0);  // removed: the default
    EXPECT_EQ(v.scene["run"]["dt"].get<double>(), 1e-5);
    json rest = v.scene;
    rest["run"]["dt"] = base.scene["run"]["dt"];
    EXPECT_EQ(rest, base.scene);  // every other scene key is the base's
    EXPECT_EQ(v.pressures_mpa, base.pressures_mpa);
    EXPECT_EQ(v.shear.duration, base.shear.duration);
    EXPECT_NE(v.canonical, base.canonical);

    // A variant of the variant: its keys win, the first variant's stay.
    write_text(dir / "twice.json", json{{"base", "rungs/dt.json"},
                                        {"scene", {{"run", {{"integrator", "velocity_verlet"}}}}}}
                                       .dump());
    const campaign::Spec w = campaign::read_spec((dir / "twice.json").string());
    EXPECT_EQ(w.name, "smoke_dt");
    EXPECT_EQ(w.scene["run"]["dt"].get<double>(), 1e-5);
    EXPECT_EQ(w.scene["run"]["integrator"], "velocity_verlet");
    fs::remove_all(dir);
}

TEST(CampaignBase, ASceneNamedByTheVariantReplacesTheBasesRelativeToTheVariant) {
    const fs::path dir = scratch_dir("base_scene");
    fs::copy_file(source + "/campaigns/scenes/reduced.json", dir / "mine.json");
    write_text(dir / "v.json", json{{"base", smoke}, {"scene", "mine.json"}}.dump());
    const campaign::Spec v = campaign::read_spec((dir / "v.json").string());
    EXPECT_EQ(v.scene, json::parse(read_text(dir / "mine.json")));
    EXPECT_EQ(fs::path(v.scene_folder), dir);
    fs::remove_all(dir);
}

// What we ship parses: the studies and the fidelity ladder's rungs (each with its one change).
TEST(CampaignBase, EveryShippedCampaignFileIsValidAndEachRungDiffersFromTheFullModel) {
    const campaign::Spec quick = campaign::read_spec(source + "/campaigns/quick.json");
    int rungs = 0;
    for (const char* folder : {"/campaigns", "/campaigns/fidelity"})
        for (const auto& e : fs::directory_iterator(source + folder)) {
            if (e.path().extension() != ".json") continue;
            SCOPED_TRACE(e.path().string());
            campaign::Spec s;
            EXPECT_NO_THROW(s = campaign::read_spec(e.path().string()));
            if (std::string(folder) == "/campaigns/fidelity") {
                ++rungs;
                EXPECT_NE(s.canonical, quick.canonical);
                EXPECT_EQ(s.pressures_mpa, quick.pressures_mpa);  // the same study, one change
                EXPECT_EQ(s.amplitudes, quick.amplitudes);
            }
        }
    EXPECT_GE(rungs, 5);
}

// {"scene": {"base": FILE, ...}}: the scene file with the other keys merged in; the quick study
// states its protocol this way on the shared reduced scene.
TEST(CampaignBase, ASceneWithABaseIsThatSceneFileWithItsKeysMergedIn) {
    const campaign::Spec quick = campaign::read_spec(source + "/campaigns/quick.json");
    json expected = json::parse(read_text(source + "/campaigns/scenes/reduced.json"));
    expected["stiffness_scaling"] = "radius";
    expected["mass"] = "r3";
    EXPECT_EQ(quick.scene, expected);
    EXPECT_EQ(fs::path(quick.scene_folder), fs::path(source) / "campaigns" / "scenes");

    // A variant's scene patch lands on top of the base's based scene...
    const campaign::Spec seed2 = campaign::read_spec(source + "/campaigns/fidelity/seed2.json");
    EXPECT_EQ(seed2.scene["mass"], "r3");
    EXPECT_EQ(seed2.scene["particles"]["generate"]["seed"], 2);
    // ...while a variant's own based scene replaces the base's, as a scene file would.
    const fs::path dir = scratch_dir("scene_base");
    fs::copy_file(source + "/campaigns/scenes/reduced.json", dir / "mine.json");
    write_text(dir / "v.json", json{{"base", source + "/campaigns/quick.json"},
                                    {"scene", {{"base", "mine.json"}, {"damping", 7.0}}}}
                                   .dump());
    const campaign::Spec v = campaign::read_spec((dir / "v.json").string());
    json mine = json::parse(read_text(dir / "mine.json"));
    mine["damping"] = 7.0;
    EXPECT_EQ(v.scene, mine);  // no "mass" from quick.json's scene
    EXPECT_EQ(fs::path(v.scene_folder), dir);

    const fs::path bad = dir / "bad.json";
    write_text(bad, json{{"base", smoke}, {"scene", {{"base", "nowhere.json"}}}}.dump());
    EXPECT_NE(
        refusal(bad).find(bad.string() +
                          ": /scene/base = \"nowhere.json\": must name an existing scene file"),
        std::string::npos)
        << refusal(bad);
    write_text(bad, json{{"base", smoke}, {"scene", {{"base", 1}}}}.dump());
    EXPECT_NE(refusal(bad).find(bad.string() + ": /scene/base = 1: must name a scene file"),
              std::string::npos)
        << refusal(bad);
    fs::remove_all(dir);
}

TEST(CampaignBase, ABadBaseIsRefusedWithFileKeyAndExpectation) {
    const fs::path dir = scratch_dir("base_bad");
    const fs::path file = dir / "v.json";
    write_text(file, json{{"base", "nowhere.json"}}.dump());
    EXPECT_NE(refusal(file).find(file.string() +
                                 ": /base = \"nowhere.json\": must name an existing campaign file"),
              std::string::npos)
        << refusal(file);
    write_text(file, json{{"base", 3}}.dump());
    EXPECT_NE(refusal(file).find(file.string() + ": /base = 3: must name a campaign file"),
              std::string::npos)
        << refusal(file);
    write_text(file, json{{"base", "v.json"}}.dump());  // itself
    EXPECT_NE(refusal(file).find("bases nest deeper than 8"), std::string::npos) << refusal(file);
    // A merged key is checked like any other, and the error names the variant.
    write_text(file, json{{"base", smoke}, {"twins", 11}}.dump());
    EXPECT_NE(refusal(file).find(file.string() + ": /twins = 11: must be an integer in [0, 10]"),
              std::string::npos)
        << refusal(file);
    write_text(file, json{{"base", smoke}, {"scene", {{"boundary_sets", nullptr}}}}.dump());
    EXPECT_NE(refusal(file).find("must define a boundary set named \"substrate_outer\""),
              std::string::npos)
        << refusal(file);
    fs::remove_all(dir);
}

// Listed times are not picked: a picking key beside them is refused (it was once ignored).
TEST(CampaignBase, PickingKeysBesideListedTimesAreRefused) {
    const fs::path dir = scratch_dir("listed_times");
    const fs::path file = dir / "v.json";
    for (const json& extra : {json{{"pick", "online"}}, json{{"count", 2}}, json{{"after", 0.1}}}) {
        json times = {{"times", {0.35, 0.5}}};
        times.update(extra);
        write_text(file, json{{"base", smoke}, {"vibration_times", times}}.dump());
        const std::string key = extra.begin().key();
        EXPECT_NE(refusal(file).find(file.string() + ": /vibration_times/" + key + " = " +
                                     extra.begin()->dump() +
                                     ": must be absent with \"times\" (listed times are not "
                                     "picked)"),
                  std::string::npos)
            << refusal(file);
    }
    write_text(file, json{{"base", smoke}, {"vibration_times", {{"times", {0.35, 0.5}}}}}.dump());
    EXPECT_EQ(refusal(file), "");
    fs::remove_all(dir);
}

}  // namespace
