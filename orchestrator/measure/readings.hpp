#pragma once
// Further readings of the study's measures, beside the stored ones (which they never replace;
// docs/reference/database.md, "Readings"). Pure functions of sampled series.
//
// Friction read four ways from a reference's series, in two phases:
//   driver       = tau_driver / sigma_driver                       (the stored mu)
//   mean_normal  = tau_driver / ((sigma_driver + sigma_substrate) / 2)
//   sum_normal   = tau_driver / (sigma_driver + sigma_substrate)   (both walls' normal forces
//                  added: half of mu by arithmetic alone, no physics)
//   substrate    = tau_substrate / sigma_substrate                 (the substrate's side)
//   phases: loading = from the start of shear to the peak of the driver's mu; steady = the second
//   half of the shear (the start of shear: the first sample whose drive_x has moved).
// Slipping over sticking contacts per interaction group (observe/contact_groups.hpp): the peak
// excess of the perturbed run over its control, as rs_excess_peak is for the mixed count.
// The energy release E = sum of (K_pert - K_0) gammadot dt read several ways: K total or bulk; K_0
// the control's K at the same step (the stored E) or a background of the reference's K (its median
// outside slips over the steady state, or over the 1 t0 before W); gammadot = drive rate over the
// blocks' distance (the stored thickness) or over the gouge alone (gouge_thickness); summed over W
// or over W and the extension.

#include "db/readings.hpp"
#include "observe/series.hpp"

#include <string>
#include <vector>

namespace gouge::measure {

inline constexpr double paper_mu_low = 0.1, paper_mu_high = 0.3;  // Ferdowsi et al. 2013
inline constexpr double background_span = 1.0;  // t0 of the reference before W ("before")

using MuReading = db::MuReading;

// The readings of a reference series (both phases, all four readings; a reading the file does not
// have, older than version 5, has 0 samples and NaN values).
std::vector<MuReading> mu_readings(const Series& reference);

// Whether the paper's definition ("the shear stress of the granular layer divided by its
// confining stress") supports a reading: all but sum_normal, which divides by two confining
// stresses.
bool supported_by_definition(const std::string& reading);
// Offered: supported, and its steady p5..p95 lies inside the paper's 0.1..0.3.
bool offered(const MuReading& steady);

using GroupExcess = db::GroupExcess;
std::vector<GroupExcess> group_excess(const Series& pert, const Series& control, double wb,
                                      double we, double xe);

// The reference's K background: the median of `k_column` over [from, to] outside its slips
// (measure/slips.hpp; a slip's samples from 0.05 t0 before its start to 0.3 t0 after its end are
// left out, as reports/regime.py does), NaN without samples.
double k_background(const Series& reference, const std::string& k_column, double from, double to);

using EnergyReading = db::EnergyReading;
// Every combination; `control` and `total`, `blocks`, `W` is the stored energy_release, bit for
// bit.
std::vector<EnergyReading> energy_readings(const Series& pert, const Series& control,
                                           const Series& reference, double wb, double we,
                                           double xe);

}  // namespace gouge::measure
