#pragma once
// Fills the readings tables (db/readings.hpp) of a campaign folder from its run files: every done
// reference and measured perturbed run without readings yet. The database stays an index of the
// folder: the readings are derived from the files, so any folder (one made before the readings
// too) gets them. The caller must be the folder's one writer.

#include "db/store.hpp"

#include <ostream>
#include <string>

namespace gouge::measure {

struct FilledReadings {
    int references = 0, perturbed = 0;
    int unreadable = 0;  // runs whose files are missing or corrupt (named on the log)
};

FilledReadings fill_readings(db::Store& store, const std::string& dir, std::ostream& log);

}  // namespace gouge::measure
