#pragma once
// The one definition of a slip (docs/regimes.md; reports/regime.py is its Python twin): a drop of
// mu by more than 0.01 within 0.05 t0. It starts at the peak it falls from (the largest mu from
// 0.05 t0 before the drop to its bottom) and ends where mu stops falling; slips less than 0.1 t0
// apart are one. Windows are in time, so that a series sampled densely in one part and sparsely in
// another is read alike.

#include "observe/series.hpp"

#include <utility>
#include <vector>

namespace gouge::measure {

struct SlipRule {
    double drop = 0.01, within = 0.05, merge = 0.1;
};

// [(start, end)] of every slip of mu(t), t ascending.
std::vector<std::pair<double, double>> slips(const std::vector<double>& t,
                                             const std::vector<double>& mu, SlipRule rule = {});

// The start of the first slip starting at or after `from` (NaN: none in the series).
double next_slip(const Series& s, double from, SlipRule rule = {});

}  // namespace gouge::measure
