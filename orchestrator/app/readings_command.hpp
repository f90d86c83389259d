#pragma once
// `campaign query DIR mu-readings | rs-groups | energy-exponents`: the readings of
// orchestrator/measure/reading_tables.hpp. The readings tables are filled from the run files
// first, unless a campaign process holds the folder (it is the one writer then; the tables show
// what was filled before).

#include <optional>
#include <ostream>
#include <string>

namespace gouge {

bool is_reading_table(const std::string& what);
int print_reading_query(const std::string& dir, const std::string& what,
                        std::optional<double> pressure, const std::string& format, bool in_use);
// Fills the readings of a folder this process writes (the end of `campaign run` / `resume`). A
// failure (a full disk) is a warning: the study's results stand, and a query fills them later.
void fill_folder_readings(const std::string& dir, std::ostream& log);

}  // namespace gouge
