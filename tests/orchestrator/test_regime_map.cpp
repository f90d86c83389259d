// A study of references only over pressure x shear speed (docs/regime-map/README.md): the keys
// shear.velocities, shear.drive_distance and "servo_gain": "auto" validated like every other key;
// the plan (one consolidation per pressure serving every speed, each speed's duration D / V and
// servo gain by the rule); and end to end on the smoke scene, 2 pressures x 2 speeds, classified,
// with a resume after kill -9 giving the table of the uninterrupted run.

#include "campaign/spec.hpp"
#include "core/errors.hpp"
#include "db/migrations.hpp"
#include "db/store.hpp"
#include "io/scene_loader.hpp"
#include "plan/plan.hpp"
#include "plan/shear_cells.hpp"
#include "support/command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

using namespace gouge;
using namespace gouge::test;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string bin = std::string(GOUGE_BINARY_DIR) + "/bin/campaign";
const std::string smoke = std::string(GOUGE_SOURCE_DIR) + "/campaigns/smoke.json";

// The smoke study made a regime map: 20 and 40 MPa x V = 0.004 and 0.01 over 0.004 L0 of drive
// (1 and 0.4 t0), references only; then `patch` merged in.
json regime_map_doc(const json& patch = json::object()) {
    json spec = json::parse(std::ifstream(smoke));
    spec["scene"] = std::string(GOUGE_SOURCE_DIR) + "/campaigns/scenes/smoke.json";
    spec["name"] = "smoke_regime_map";
    spec["pressures_MPa"] = {20, 40};
    spec.merge_patch({{"shear",
                       {{"velocity", nullptr},
                        {"velocities", {0.01, 0.004}},
                        {"duration", nullptr},
                        {"drive_distance", 0.004},
                        {"servo_gain", "auto"}}},
                      {"amplitudes", nullptr},
                      {"vibration_times", nullptr},
                      {"vibration", nullptr},
                      {"twins", nullptr}});
    spec.merge_patch(patch);
    return spec;
}

fs::path write_spec(const fs::path& dir, const std::string& name, const json& doc) {
    fs::create_directories(dir);
    const fs::path file = dir / name;
    std::ofstream(file) << doc.dump(1);
    return file;
}

// The message of the ConfigError that parsing `doc` throws ("" if none).
std::string refusal(const json& doc) {
    try {
        campaign::parse_spec(doc, "map.json", std::string(GOUGE_SOURCE_DIR) + "/campaigns");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(RegimeMapSpec, SpeedsDistanceAndGainsPerCellAndOneConsolidationPerPressure) {
    const campaign::Spec s = campaign::parse_spec(regime_map_doc(), "map.json", "");
    EXPECT_TRUE(s.references_only);
    EXPECT_EQ(s.shear.velocities, (std::vector<double>{0.004, 0.01}));  // ascending
    EXPECT_TRUE(s.shear.servo_gain_per_cell);
    const double area = 12 * 5.464101615137754;  // the smoke scene's lx x its Z walls' gap
    EXPECT_DOUBLE_EQ(plan::stress_area(s), area);
    // The gain rule's area is the one the solver measures σn over.
    EXPECT_EQ(load_scene(s.scene, "map.json", s.scene_folder).sim.observe.area, area);
    int consolidations = 0;
    std::set<std::string> ids;
    for (const db::RunRow& r : plan::plan_runs(s)) {
        ids.insert(r.id);
        EXPECT_NE(r.kind, "perturbed");
        if (r.kind == "consolidate") ++consolidations;
        if (r.kind != "reference") continue;
        ASSERT_TRUE(r.velocity);
        const json shear = json::parse(r.params_json).at("shear");
        EXPECT_DOUBLE_EQ(shear.at("velocity").get<double>(), *r.velocity);
        EXPECT_DOUBLE_EQ(shear.at("duration").get<double>(), 0.004 / *r.velocity);
        const double gain = 0.25 * *r.velocity / (0.01 * plan::model_stress(r.pressure_mpa) * area);
        EXPECT_NEAR(shear.at("servo_gain").get<double>(), gain, gain * 1e-12);
        EXPECT_FALSE(shear.contains("velocities") || shear.contains("drive_distance"));
    }
    EXPECT_EQ(consolidations, 2);
    EXPECT_EQ(ids.size(), 6u);  // 2 consolidations + 4 references, all distinct
    // A cap on the rule's gains, and an explicit gain for every cell.
    const campaign::Spec capped =
        campaign::parse_spec(regime_map_doc({{"shear", {{"servo_gain_max", 1e-7}}}}), "m", "");
    EXPECT_DOUBLE_EQ(plan::shear_cell(capped, 20, 0.01).servo_gain, 1e-7);
    const campaign::Spec given =
        campaign::parse_spec(regime_map_doc({{"shear", {{"servo_gain", 3e-6}}}}), "m", "");
    EXPECT_FALSE(given.shear.servo_gain_per_cell);
    EXPECT_DOUBLE_EQ(plan::shear_cell(given, 40, 0.004).servo_gain, 3e-6);
}

TEST(RegimeMapSpec, AStudyWithoutTheNewKeysKeepsItsShearObjectAndSoItsIds) {
    for (const char* name : {"smoke", "quick", "paper"}) {
        const campaign::Spec s =
            campaign::read_spec(std::string(GOUGE_SOURCE_DIR) + "/campaigns/" + name + ".json");
        EXPECT_FALSE(plan::per_cell_shear(s)) << name;
        EXPECT_FALSE(s.references_only) << name;
        int references = 0;
        for (const db::RunRow& r : plan::plan_runs(s)) {
            if (r.kind != "reference") continue;
            ++references;
            EXPECT_EQ(json::parse(r.params_json).at("shear"), s.canonical.at("shear")) << name;
            EXPECT_EQ(r.velocity, s.shear.velocity) << name;
        }
        EXPECT_EQ(references, static_cast<int>(s.pressures_mpa.size())) << name;
    }
}

// The run ids are the study's identity: a run keeps its id across builds, so a published result
// names the run it came from. These are ids of the paper study run 2026-12-17 with the build of
// afade0e, before the regime-map keys existed: its consolidations and references (from that
// study's database) and three perturbed runs that docs/paper-study/drops.csv names. Today's plan
// must still contain them, with the same number of runs of each kind.
TEST(RegimeMapSpec, ThePaperStudysRunIdsAreTheOnesItsPublishedResultsName) {
    const campaign::Spec s =
        campaign::read_spec(std::string(GOUGE_SOURCE_DIR) + "/campaigns/paper.json");
    std::map<std::string, int> kinds;
    std::set<std::string> ids;
    for (const db::RunRow& r : plan::plan_runs(s)) {
        ++kinds[r.kind];
        ids.insert(r.id);
    }
    EXPECT_EQ(kinds["consolidate"], 2);
    EXPECT_EQ(kinds["reference"], 2);
    EXPECT_EQ(kinds["perturbed"], 360);
    for (const char* id : {"10fed6139d657d7e5e1f90a16b39891e",   // consolidation, 4 MPa
                           "dd04acdf918e26448ec4f54efc6baae6",   // consolidation, 40 MPa
                           "cf59e6dec7b016d6aabe46dce9e82f06",   // reference, 4 MPa
                           "7b7c91d35119ec13a39554e009df7a31",   // reference, 40 MPa
                           "d069fd2aa17687619f6550d7105dc4f9",   // 4 MPa, first time, control
                           "f61a41d19d1d135604b1cdfa8ed39540",   // 4 MPa, first time, twin 1
                           "6e1e54837322ba114d38d2fab45e3489"})  // 40 MPa, first time, A 4e-5
        EXPECT_EQ(ids.count(id), 1u) << id;
}

// The fast rows of the regime map are the whole grid's cells at V >= 0.004, with the same ids:
// a study run as the fast file and resumed as the whole grid reruns nothing.
TEST(RegimeMapSpec, TheFastRowsAreTheWholeGridsRunsAtTheirSpeeds) {
    const std::string dir = std::string(GOUGE_SOURCE_DIR) + "/campaigns/";
    std::map<std::string, std::string> whole;  // id -> kind
    for (const db::RunRow& r :
         plan::plan_runs(campaign::read_spec(dir + "regime_map_reduced.json")))
        whole[r.id] = r.kind;
    const auto fast = plan::plan_runs(campaign::read_spec(dir + "regime_map_reduced_fast.json"));
    EXPECT_EQ(fast.size(), 7u + 21u);
    EXPECT_EQ(whole.size(), 7u + 35u);
    for (const db::RunRow& r : fast) {
        ASSERT_EQ(whole.count(r.id), 1u) << r.id;
        EXPECT_EQ(whole[r.id], r.kind) << r.id;
        if (r.kind == "reference") {
            EXPECT_GE(r.velocity.value_or(0.0), 0.004) << r.id;
        }
    }
}

// A database of schema 3 migrated to 4: its references get their V from their parameters, the
// regimes table is there (empty), and a regime row goes in and comes out of the query.
TEST(RegimeMapStore, MigratingASchemaThreeDatabaseFillsTheSpeedsOfItsReferences) {
    const fs::path dir = scratch_dir("regime_map_store");
    const std::string path = (dir / "campaign.db").string();
    {
        db::Connection c(path, false);
        for (int k = 0; k < 3; ++k) c.exec(db::migrations()[k]);
        c.exec("UPDATE schema_version SET version = 3;"
               "INSERT INTO campaigns VALUES (1, 'old', 'old.json', 'h', '{}', 0);"
               "INSERT INTO runs (id, campaign_id, kind, pressure_mpa, state, params_json) VALUES "
               "('ref', 1, 'reference', 40, 'done', '{\"shear\": {\"velocity\": 0.004}}'), "
               "('con', 1, 'consolidate', 40, 'done', '{}');");
    }
    db::Store store(path);
    EXPECT_EQ(store.schema_version(), 5);
    const auto ref = store.run("ref");
    ASSERT_TRUE(ref && ref->velocity);
    EXPECT_DOUBLE_EQ(*ref->velocity, 0.004);
    EXPECT_FALSE(store.run("con")->velocity);
    EXPECT_TRUE(store.references_with_regime().empty());
    db::Regime g;
    g.reference_id = "ref";
    g.drive_distance = 0.25;
    g.slips = 1;
    g.k_jump_log_se = INFINITY;  // one slip: stored as NULL
    g.regime_class = "transitional";
    g.borderline = true;
    g.borderline_rules = "k_jump";
    store.set_regime(g);
    const db::Table t = db::query_regimes(store.connection(), std::nullopt);
    ASSERT_EQ(t.rows.size(), 1u);
    const std::string csv = db::format_table(t, "csv");
    EXPECT_NE(csv.find("40,0.004,0.25,1,"), std::string::npos) << csv;
    EXPECT_NE(csv.find(",transitional,1,k_jump,ref"), std::string::npos) << csv;
    fs::remove_all(dir);
}

struct BadKey {
    const char* name;
    json patch;
    const char* expected;
};

TEST(RegimeMapSpec, BadKeysAreRefusedNamingFilePointerAndExpectation) {
    const std::vector<BadKey> cases = {
        {"velocity_and_velocities",
         {{"shear", {{"velocity", 0.004}}}},
         "map.json: /shear/velocities = [0.01,0.004]: must be absent with /shear/velocity"},
        {"negative_speed",
         {{"shear", {{"velocities", {0.004, -1}}}}},
         "map.json: /shear/velocities/1 = -1: must be > 0 (L0/t0)"},
        {"repeated_speed",
         {{"shear", {{"velocities", {0.004, 0.004}}}}},
         "/shear/velocities/1 = 0.004: must differ from the other speeds"},
        {"distance_and_duration",
         {{"shear", {{"duration", 2.0}}}},
         "/shear/drive_distance = 0.004: must be absent with /shear/duration"},
        {"negative_distance", {{"shear", {{"drive_distance", -1}}}}, "/shear/drive_distance = -1"},
        {"gain_word",
         {{"shear", {{"servo_gain", "fast"}}}},
         "/shear/servo_gain = \"fast\": must be a gain > 0 (L0/(t0 force)) or \"auto\""},
        {"cap_without_rule",
         {{"shear", {{"servo_gain", 1e-6}, {"servo_gain_max", 1e-5}}}},
         "/shear/servo_gain_max = 1e-05: caps the gains of \"servo_gain\": \"auto\" only"},
        {"twins_without_perturbed_runs",
         {{"twins", 1}},
         "/twins = 1: must be absent in a study of references only"},
        {"several_speeds_with_vibrations",
         {{"amplitudes", {1e-5}}, {"vibration_times", {{"times", {0.3}}}}},
         "/shear/velocities = [0.01,0.004]: several speeds need a study of references only"},
        {"amplitudes_alone",
         {{"amplitudes", {1e-5}}, {"shear", {{"velocities", {0.004}}}}},
         "/vibration_times"},
    };
    for (const BadKey& c : cases) {
        const std::string why = refusal(regime_map_doc(c.patch));
        EXPECT_NE(why.find(c.expected), std::string::npos) << c.name << ": " << why;
    }
}

// A gain past the servo's stability limit on the scene is bad input before anything runs.
TEST(RegimeMapSpec, AGainPastTheServosStabilityLimitIsRefusedByThePreflight) {
    const fs::path dir = scratch_dir("regime_map_servo");
    const fs::path file =
        write_spec(dir, "soft.json", regime_map_doc({{"pressures_MPa", {0.01, 20}}}));
    const CommandResult r =
        run_command(bin + " run " + file.string() + " --workdir " + (dir / "work").string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("/shear/servo_gain (\"auto\"): the reference at 0.01 MPa"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("past the servo's stability limit"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "work"));
    fs::remove_all(dir);
}

json regimes(const fs::path& dir) {
    const CommandResult r = run_command(bin + " query " + dir.string() + " regimes --format json");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return json::parse(r.out);
}

TEST(CampaignRegimeMap, TwoPressuresTwoSpeedsClassifyAndResume) {
    const fs::path dir = scratch_dir("regime_map_run");
    const fs::path file = write_spec(dir, "map.json", regime_map_doc());
    const auto t0 = std::chrono::steady_clock::now();
    const CommandResult r = run_command(bin + " run " + file.string() + " --workdir " +
                                        (dir / "whole").string() + " --threads-per-run 1");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("[info] planned: 6 runs"), std::string::npos) << r.out;
    const json table = regimes(dir / "whole");
    ASSERT_EQ(table.size(), 4u) << table.dump(1);
    const std::set<std::string> classes = {"stick-slip", "steady sliding", "transitional"};
    std::set<std::pair<double, double>> cells;
    for (const json& row : table) {
        cells.insert({row.at("pressure_mpa").get<double>(), row.at("velocity").get<double>()});
        EXPECT_DOUBLE_EQ(row.at("drive_distance").get<double>(), 0.004);
        EXPECT_TRUE(classes.count(row.at("class").get<std::string>())) << row.dump();
        const int border = row.at("borderline").get<int>();
        EXPECT_TRUE(border == 0 || border == 1);
        EXPECT_DOUBLE_EQ(row.at("slip_rate").get<double>(), row.at("slips").get<double>() / 0.002);
        // The servo held sigma_n within 1 % of its target (the rule's purpose).
        const double p = row.at("pressure_mpa").get<double>();
        EXPECT_NEAR(row.at("sigma_p5_mpa").get<double>(), p, 0.01 * p) << row.dump();
        EXPECT_NEAR(row.at("sigma_p95_mpa").get<double>(), p, 0.01 * p) << row.dump();
    }
    EXPECT_EQ(cells, (std::set<std::pair<double, double>>{
                         {20, 0.004}, {20, 0.01}, {40, 0.004}, {40, 0.01}}));
    const CommandResult runs = run_command(bin + " query " + (dir / "whole").string() +
                                           " --sql \"select kind, count(velocity) as v, "
                                           "count(*) as n from runs group by kind\" --format csv");
    EXPECT_NE(runs.out.find("consolidate,0,2"), std::string::npos) << runs.out;
    EXPECT_NE(runs.out.find("reference,4,4"), std::string::npos) << runs.out;

    // Killed (kill -9) half way through, then resumed: the table of the uninterrupted run.
    const fs::path killed = dir / "killed";
    run_command("timeout -s KILL " + std::to_string(std::max(0.5, seconds / 2)) + " " + bin +
                " run " + file.string() + " --workdir " + killed.string() + " --threads-per-run 1");
    const CommandResult st = run_command(bin + " status " + killed.string());
    if (st.out.find("reference: done=4") == std::string::npos) {  // killed before the end
        EXPECT_NE(st.out.find("not running: `campaign resume"), std::string::npos) << st.out;
    }
    const CommandResult resumed =
        run_command(bin + " resume " + killed.string() + " --threads-per-run 1");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
    json a = table, b = regimes(killed);
    EXPECT_EQ(a, b);
    // A resume of the finished study runs nothing and keeps the table.
    const CommandResult again =
        run_command(bin + " resume " + (dir / "whole").string() + " --threads-per-run 1");
    EXPECT_EQ(again.exit_code, 0) << again.out;
    EXPECT_EQ(again.out.find("[info] start "), std::string::npos) << again.out;
    EXPECT_EQ(regimes(dir / "whole"), table);
    fs::remove_all(dir);
}

}  // namespace
