#pragma once
// The measures of weakening (docs/reference/database.md), as pure functions of sampled series, and
// the threshold rule. A perturbed run and its control are paired step for step; d(t) is a
// difference of the two (μ_ref − μ_pert, R_s,pert − R_s,ref), treated as piecewise linear between
// samples.
//
//   cycle-averaged drop  = max over centres c in [lo, hi] of mean of d over [c − span/2, c +
//   span/2]
//                          (span = 3 vibration periods; windows inside the samples), which removes
//                          the reversible modulation of μ at f0 and 2 f0 by the vibration itself
//   persistent deficit   = mean of d over the extension [W's end, run's end]
//   twin spread          = RMS of a measure over the twins (its value for the control is 0)
//   threshold amplitude  = the smallest A whose measure, and that of every larger A, exceeds the
//                          noise floor 3 × twin spread

#include "measure/statistics.hpp"

#include <optional>
#include <vector>

namespace gouge::measure {

inline constexpr double noise_factor = 3.0;   // floor = noise_factor × twin spread
inline constexpr double cycle_periods = 3.0;  // the cycle average spans this many periods

// Mean of the piecewise-linear d(t) over [a, b] (its integral / (b − a)); the samples must cover
// [a, b] (t ascending). NaN if they do not or b <= a.
double interval_mean(const std::vector<double>& t, const std::vector<double>& d, double a,
                     double b);

// Largest mean of d over [c − span/2, c + span/2] for the sample times c in [lo, hi] whose window
// lies inside the samples; NaN if there is none.
double max_moving_mean(const std::vector<double>& t, const std::vector<double>& d, double span,
                       double lo, double hi);

// RMS of the twins' measures; NaN without twins (or if any is not finite).
double twin_spread(const std::vector<double>& twin_values);

// amplitudes ascending, values[k] the measure at amplitudes[k]: the smallest amplitude whose value
// and every larger amplitude's value exceed `floor`. None if there is no such amplitude or the
// floor is not finite.
std::optional<double> threshold_amplitude(const std::vector<double>& amplitudes,
                                          const std::vector<double>& values, double floor);

}  // namespace gouge::measure
