#pragma once
// Event measures of SPEC §6: a perturbed run against its time-aligned reference over the
// vibration window W. Both series start from the same checkpoint and are sampled at every step
// inside W, so their samples are paired by step number.
//
//   friction_drop        = max over W of (mu_ref - mu_pert)
//   friction_drop_start  = mu_pert at the start of W - min over W of mu_pert
//   stress_drop          = friction_drop * sigma_n
//   energy_release       = sum over W of (K_pert - K_ref) * gammadot * dt   (the paper's E)
//                          gammadot = (drive_x rate) / thickness of the perturbed run
//   energy_integral      = sum over W of (K_pert - K_ref) * dt
//   rs_peak, rs_final    = max over W and last value in W of the perturbed slip/stick ratio

#include "db/store.hpp"
#include "observe/series.hpp"

namespace gouge::measure {

db::Measures compare(const Series& pert, const Series& ref, double window_begin, double window_end,
                     double sigma_n);

}  // namespace gouge::measure
