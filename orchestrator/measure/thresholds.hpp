#pragma once
// The threshold amplitudes of weakening (docs/reference/database.md): per pressure and vibration
// time, and per pressure over the median of the times, the smallest amplitude whose measure, and
// that of every larger amplitude, exceeds 3 × the spread of the twins (the chaos floor). Two
// measures: the persistent friction deficit and the paper's energy release E.

#include "db/store.hpp"

#include <optional>
#include <string>
#include <vector>

namespace gouge::measure {

struct WeakeningRow {
    double pressure_mpa = 0;
    int vibration_index = 0;
    double t_prime = 0;
    double amplitude = 0;
    int twin = 0;  // 0: not a twin
    double friction_deficit = 0, energy_release = 0;
};

struct Threshold {
    double pressure_mpa = 0;
    std::optional<int> vibration_index;  // none: over the median of the vibration times
    double t_prime = 0;                  // NaN for the median
    std::string measure;                 // friction_deficit | energy_release
    int twins = 0;     // twins behind the floor (per time; the fewest for the median)
    double floor = 0;  // 3 x twin spread (the median of the times' floors)
    std::optional<double> amplitude;  // none: no amplitude is above the floor for good
};

std::vector<Threshold> thresholds(const std::vector<WeakeningRow>& rows);

// The rows of db::query_weakening.
std::vector<WeakeningRow> weakening_rows(const db::Table& t);
// For printing: one row per threshold, with the paper's bound (Ferdowsi et al. 2013: no measurable
// energy release for A <= 1e-6 L0 at 40 MPa and A <= 5e-7 L0 at 4 MPa).
db::Table threshold_table(const std::vector<Threshold>& t);

}  // namespace gouge::measure
