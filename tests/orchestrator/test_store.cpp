// The results store opens a database written by schema 1 and migrates it: old rows keep their
// values, the new columns are NULL, and new runs and measures go in beside them.

#include "db/migrations.hpp"
#include "db/store.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace gouge;
namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(Store, MigratesASchemaOneDatabaseKeepingItsRows) {
    const fs::path dir = fs::temp_directory_path() / ("gouge_store_" + std::to_string(getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "campaign.db").string();
    fs::remove(path);
    {
        db::Connection c(path, false);
        c.exec(read_text(std::string(GOUGE_SOURCE_DIR) + "/db/migrations/0001_init.sql"));
        c.exec("INSERT INTO campaigns VALUES (1, 'old', 'old.json', 'h', '{}', 0);"
               "INSERT INTO runs (id, campaign_id, kind, pressure_mpa, vibration_index, t_prime, "
               "amplitude, state, params_json) VALUES ('ref', 1, 'reference', 40, NULL, NULL, "
               "NULL, 'done', '{}'), ('old', 1, 'perturbed', 40, 0, 2.0, 1e-5, 'done', '{}');"
               "INSERT INTO measures (run_id, window_begin, window_end, mu_start, friction_drop, "
               "friction_drop_start, stress_drop, energy_release, energy_integral) "
               "VALUES ('old', 1.96, 2.06, 0.3, 0.02, 0.01, 120, 1e-6, 1e-5);");
    }
    db::Store store(path);
    EXPECT_EQ(store.schema_version(), 5);
    EXPECT_EQ(store.schema_version(), static_cast<int>(db::migrations().size()));

    db::RunRow twin;
    twin.id = "twin";
    twin.kind = "perturbed";
    twin.pressure_mpa = 40;
    twin.vibration_index = 0;
    twin.amplitude = 0.0;
    twin.twin = 1;
    twin.parent = "ref";
    twin.params_json = "{}";
    store.add_run(1, twin);
    db::Measures m;
    m.friction_drop = 1e-4;
    m.friction_deficit = -2e-6;
    m.extension_end = 2.16;
    store.mark_done("twin", "runs/twin.h5", 1, 10, 100, nlohmann::json::object(), m);
    EXPECT_EQ(store.run("twin")->twin, 1);
    EXPECT_FALSE(store.run("old")->twin);

    const db::Table t = db::query_friction_drops(store.connection(), 40.0);
    ASSERT_EQ(t.rows.size(), 2u);
    auto col = [&](const std::string& name) {
        return std::find(t.columns.begin(), t.columns.end(), name) - t.columns.begin();
    };
    // ordered by amplitude: the twin (A = 0) first
    EXPECT_EQ(std::get<double>(t.rows[0][col("friction_deficit")]), -2e-6);
    EXPECT_EQ(std::get<std::int64_t>(t.rows[0][col("twin")]), 1);
    EXPECT_TRUE(std::holds_alternative<std::nullptr_t>(t.rows[0][col("friction_drop_cycle")]));
    EXPECT_EQ(std::get<double>(t.rows[1][col("friction_drop")]), 0.02);
    EXPECT_TRUE(std::holds_alternative<std::nullptr_t>(t.rows[1][col("friction_deficit")]));
    EXPECT_TRUE(std::holds_alternative<std::nullptr_t>(t.rows[1][col("twin")]));

    // A second open finds nothing to migrate.
    db::Store again(path);
    EXPECT_EQ(again.schema_version(), 5);
    fs::remove_all(dir);
}

}  // namespace
