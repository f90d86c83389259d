#pragma once
// The event measures (docs/reference/database.md): a perturbed run against its time-aligned
// reference over the vibration window W. Both series start from the same checkpoint and are sampled
// at every step inside W, so their samples are paired by step number.
//
//   friction_drop        = max over W of (mu_ref - mu_pert)
//   friction_drop_start  = mu_pert at the start of W - min over W of mu_pert
//   stress_drop          = friction_drop * sigma_n
//   energy_release       = sum over W of (K_pert - K_ref) * gammadot * dt   (the paper's E)
//                          gammadot = (drive_x rate) / thickness of the perturbed run
//   energy_integral      = sum over W of (K_pert - K_ref) * dt
//   rs_peak, rs_final    = max over W and last value in W of the perturbed slip/stick ratio
//
// Over W and the extension to xe (the run's end, up to its last sample at or before xe +
// time_slack; measure/weakening.hpp has the functions):
//   friction_drop_cycle  = max over W of the mean of (mu_ref - mu_pert) over 3 periods
//   friction_deficit     = mean of (mu_ref - mu_pert) over the extension [we, xe]
//   energy_release_after = the sum of E's terms over the extension
//   rs_excess_peak       = max over W + extension of (R_s,pert - R_s,ref)
//   rs_excess_end        = mean of (R_s,pert - R_s,ref) over the extension
// (NaN, stored as NULL, when there is no extension.)

#include "db/store.hpp"
#include "observe/series.hpp"

namespace gouge::measure {

db::Measures against_control(const Series& pert, const Series& ref, double window_begin,
                             double window_end, double sigma_n, double extension_end,
                             double period);

}  // namespace gouge::measure
