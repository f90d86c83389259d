#include "app/readings_command.hpp"

#include "app/campaign_folder.hpp"
#include "db/readings.hpp"
#include "measure/fill_readings.hpp"
#include "measure/reading_tables.hpp"

#include <iostream>
#include <stdexcept>

namespace gouge {

bool is_reading_table(const std::string& what) {
    return what == "mu-readings" || what == "rs-groups" || what == "energy-exponents";
}

namespace {
void fill_readings_of(const std::string& dir, std::ostream& log) {
    db::Store store(db_of(dir));
    const measure::FilledReadings n = measure::fill_readings(store, dir, log);
    if (n.references + n.perturbed + n.unreadable > 0)
        log << "[info] readings of " << n.references << " reference(s) and " << n.perturbed
            << " perturbed run(s) filled" << (n.unreadable ? ", " : "")
            << (n.unreadable ? std::to_string(n.unreadable) + " unreadable" : "") << "\n";
}
}  // namespace

void fill_folder_readings(const std::string& dir, std::ostream& log) {
    try {
        fill_readings_of(dir, log);
    } catch (const std::runtime_error& e) {
        log << "[warn] the readings were not filled (" << e.what() << "); `campaign query " << dir
            << " mu-readings` fills them\n";
    }
}

int print_reading_query(const std::string& dir, const std::string& what,
                        std::optional<double> pressure, const std::string& format, bool in_use) {
    if (in_use)
        std::cerr << "[info] " << dir << " is being run: its readings are shown as filled so far "
                  << "(the rest once it is done)\n";
    else
        fill_folder_readings(dir, std::cerr);  // a folder it cannot write: what is there
    db::Connection c(db_of(dir), true);
    db::Table t;
    if (what == "mu-readings")
        t = measure::mu_reading_table(db::query_mu_reading_rows(c, pressure));
    else if (what == "rs-groups")
        t = measure::rs_group_table(db::query_rs_group_rows(c, pressure));
    else
        t = measure::energy_exponent_table(db::query_energy_reading_rows(c, pressure));
    std::cout << db::format_table(t, format);
    return 0;
}

}  // namespace gouge
