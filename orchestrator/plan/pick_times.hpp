#pragma once
// Picking vibration times from a reference run's mu(t) (campaigns/README.md).
//
// Slips are samples whose kinetic energy exceeds 10x the median of the candidate interval.
// With at least two slips the run is stick-slip: the candidates are the samples at least
// 0.1 t0 after a slip and 0.15 t0 before the next one (inside stick phases); N times are chosen at
// distinct shear-stress levels, the (k + 1/2)/N quantiles of mu among the candidates, at least
// 0.2 t0 apart. Otherwise (steady sliding) N times are spread evenly over the interval.

#include "observe/series.hpp"

#include <vector>

namespace gouge::plan {

struct PickResult {
    std::vector<double> times;  // absolute t'
    bool stick_slip = false;
    int slips = 0;
};

// Candidates lie in [t_from, t_to]; returns up to `count` times, ascending.
PickResult pick_vibration_times(const Series& reference, double t_from, double t_to, int count);

}  // namespace gouge::plan
