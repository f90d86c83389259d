#pragma once
// The regime of a reference shear: stick-slip, steady sliding or transitional, by the rules of
// docs/regime-map/README.md. Statistics over the second half of the drive distance; three rules,
// each with one threshold defined here:
//   (a) slips recur:    slips per L0 of drive >= slips_per_window / (D/2)
//   (b) slips dynamic:  median K jump of the slips (bulk K over its background) >= k_jump_threshold
//   (c) slips shape mu: mu's p95 - p5 >= mu_spread_threshold
// All three on the stick-slip side: stick-slip; none: steady sliding; a mix: transitional. A
// value within borderline_errors standard errors of its threshold makes the cell borderline.

#include "measure/slips.hpp"
#include "observe/series.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace gouge::measure {

// (a) a stick phase bounded by two slips: one whole stick-slip cycle in the window.
inline constexpr double slips_per_window = 2.0;
// (b) K ~ v^2: slips whose grains move ten times faster than in the flow between them.
inline constexpr double k_jump_threshold = 100.0;
// (c) the p5-p95 span of a sawtooth whose drops are the slip rule's smallest: 0.9 of a drop.
inline constexpr double mu_spread_threshold = 0.9 * SlipRule{}.drop;
// A rule's value closer to its threshold than this many standard errors: borderline.
inline constexpr double borderline_errors = 2.0;
// The K background leaves out each slip from `within` before its start to this long after its end
// (t0), as reports/regime.py does; a slip's peak is over [start, end + within].
inline constexpr double k_background_after = 0.3;
// The blocks of the window whose mu spreads give the spread's standard error.
inline constexpr int spread_blocks = 5;

enum class Regime { stick_slip, steady_sliding, transitional };
std::string regime_name(Regime r);  // "stick-slip", "steady sliding", "transitional"

struct RegimeCell {
    double window_begin = 0, window_end = 0;
    double window_distance = 0;  // L0 of drive in the window: D / 2
    int slips = 0;
    double slip_rate = 0, slip_rate_se = 0;    // per L0 of drive
    double k_jump = NAN, k_jump_log_se = NAN;  // NaN: no slip; se infinite for one slip
    double mu_p5 = 0, mu_p50 = 0, mu_p95 = 0, mu_spread_se = 0;
    double sigma_p5 = 0, sigma_p95 = 0;  // normal stress (model units)
    Regime regime = Regime::steady_sliding;
    bool borderline = false;
    std::vector<std::string> borderline_rules;  // slip_rate, k_jump, mu_spread
};

// The K jumps of `slips` in (t, k): each slip's peak over the median K outside every slip.
std::vector<double> k_jumps(const std::vector<double>& t, const std::vector<double>& k,
                            const std::vector<std::pair<double, double>>& slips);

// The regime of a reference whose shear runs from shear_start to shear_end over drive_distance
// (L0). The series needs time, mu, normal_stress and kinetic_energy (kinetic_energy_bulk is used
// when it has finite values over the whole window).
RegimeCell classify_regime(const Series& s, double shear_start, double shear_end,
                           double drive_distance);

}  // namespace gouge::measure
