#pragma once
// The readings summarised for `campaign query` (docs/reference/database.md, "Readings"), from the
// rows of db/readings.hpp:
//   mu-readings       per reference and reading: the phases' statistics, whether the paper's
//                     definition supports the reading, and whether it is offered (supported and
//                     its steady p5..p95 inside 0.1..0.3)
//   rs-groups         per pressure, group and amplitude: the median over the vibration times of
//                     the peak excess of R_s over the control, the twins' floor (3 x the RMS of
//                     the twins' values at that pressure) and whether the median is above it
//   energy-exponents  per reading of E, pressure (and all pressures) and selection of events
//                     (all: A > 0, Δτ > 0, E > 0; above_floor: also E above its time's floor):
//                     the exponent b of E ∝ Δτ^b (measure/power_law.hpp) and, per pressure, E's
//                     threshold amplitude over the median of the times (measure/thresholds.hpp)

#include "db/store.hpp"

namespace gouge::measure {

db::Table mu_reading_table(const db::Table& rows);
db::Table rs_group_table(const db::Table& rows);
db::Table energy_exponent_table(const db::Table& rows);

}  // namespace gouge::measure
