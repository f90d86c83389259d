// Fuzz target of `campaign query DIR --sql`: any text as SQL on a read-only campaign database.

#include "core/errors.hpp"
#include "db/store.hpp"
#include "targets/scratch.hpp"
#include "targets/targets.hpp"

#include <filesystem>

namespace gouge::fuzz {

void sql_query(const std::uint8_t* data, std::size_t size) {
    static const std::string db = [] {
        const std::string path = "/tmp/gouge_fuzz_" + std::to_string(::getpid()) + ".db";
        std::filesystem::remove(path);
        db::Store store(path);  // every table, empty but for one campaign
        store.ensure_campaign("fuzz", "fuzz.json", "abc", "{}");
        return path;
    }();
    try {
        db::Connection c(db, true);
        db::query_sql(c, text(data, size));
    } catch (const ConfigError&) {
    } catch (const IoError&) {
    }
}

}  // namespace gouge::fuzz
