#pragma once
// Two campaigns of one study side by side (`campaign compare`). Each campaign picks its
// own vibration times, so rows are not matched one to one: per (pressure, amplitude) each measure
// is summarised by its median over the vibration times and by its least-squares slope against the
// reference's shear-stress level at those times, and the summaries are compared. Folders of the
// same study with other random seeds give the natural spread of each median; a difference
// matters when it exceeds sqrt(2) x that spread (the spread of a difference of two draws).

#include "db/store.hpp"

#include <string>
#include <vector>

namespace gouge::measure {

// The measures compared, columns of db::query_friction_drops.
const std::vector<std::string>& compared_measures();

// One row per (pressure, amplitude, measure) present in both A and B (perturbed runs with an
// amplitude > 0; the control and its twins are left out): the medians and slopes of both, their
// differences (absolute; relative to |median A|), and with seed folders their spread and the
// difference over sqrt(2) x spread. Throws ConfigError when A and B share no (pressure,
// amplitude).
db::Table compare_studies(const db::Table& a, const db::Table& b,
                          const std::vector<db::Table>& seeds);

}  // namespace gouge::measure
