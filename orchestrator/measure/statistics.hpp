#pragma once
// The order statistics and the time tolerance that every measure shares.

#include <vector>

namespace gouge::measure {

// t0: a window end that misses a sample's time by round-off still takes that sample.
inline constexpr double time_slack = 1e-12;

// The median of the finite values of v (the mean of the middle two for an even count); NaN if
// none is finite (a measure not taken is NULL, and NaN has no order).
double median(std::vector<double> v);

// The p-th percentile (0..100) of the finite values of x, linear between order statistics
// (numpy's default); NaN if none is finite.
double percentile(std::vector<double> x, double p);

}  // namespace gouge::measure
