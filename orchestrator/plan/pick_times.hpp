#pragma once
// Picking vibration times from a reference run's mu(t) (campaigns/README.md).
//
// Slips are those of the one slip definition (measure/slips.hpp: mu falls by more than 0.01 within
// 0.05 t0). With at least two slips the run is stick-slip: the candidates are the samples at
// least 0.1 t0 after a slip's end and 0.15 t0 before the next slip's start (inside stick phases).
// `before_slip` of the N times are taken among the candidates whose next slip starts between
// `lead_min` and `lead_max` after them (the clock advance's times), at the (k + 1/2)/n quantiles
// of mu there; the others at the (k + 1/2)/(N - n) quantiles of mu among all candidates; all at
// least 0.2 t0 apart, so at distinct shear-stress levels. Otherwise (steady sliding) the N times
// are spread evenly over the interval.

#include "observe/series.hpp"

#include <vector>

namespace gouge::plan {

struct PickRule {
    int count = 0;                      // times in all
    int before_slip = 0;                // of which this many just before a slip (stick-slip only)
    double lead_min = 0, lead_max = 0;  // t0 from t' to the start of that slip
};

struct PickResult {
    std::vector<double> times;  // absolute t'
    bool stick_slip = false;
    int slips = 0;
    int before_slip = 0;  // how many of `times` came from the before-slip candidates
};

// Candidates lie in [t_from, t_to]; returns up to `rule.count` times, ascending.
PickResult pick_vibration_times(const Series& reference, double t_from, double t_to,
                                const PickRule& rule);

// Picking online ("pick": "online"): [t_from, t_to] is cut into `count` equal parts, and time k
// is the one time the rule above picks in part k from the reference's series up to `decided_at`
// (the part's end plus online_lookahead, room for the slip definition to see the next slip). It
// is decided as soon as the running reference has got there, and is the same whenever it is
// decided (the series is cut there).
inline constexpr double online_lookahead = 0.5;  // t0
struct OnlinePart {
    double from = 0, to = 0, decided_at = 0;
};
OnlinePart online_part(double t_from, double t_to, int count, int k);
// NaN when the part holds no candidate.
double pick_online(const Series& reference, const OnlinePart& part);

}  // namespace gouge::plan
