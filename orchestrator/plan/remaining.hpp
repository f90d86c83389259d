#pragma once
// What is left of a campaign, in solver steps, for `campaign status`'s ETA: every run still to
// do at its planned length, less what its checkpoints or progress say is done.

#include "campaign/spec.hpp"
#include "db/store.hpp"

#include <vector>

namespace gouge::plan {

struct RemainingWork {
    double steps = 0;          // all runs still to do, one after the other
    double longest_chain = 0;  // the longest consolidation + reference still to do (sequential)
    bool upper_bound = false;  // a consolidation is counted at its max_time (it may settle sooner)
};

RemainingWork remaining_work(const campaign::Spec& spec, const std::vector<db::RunRow>& runs,
                             db::Store& store);

// The rate an ETA uses, in steps per second of one run: that of the runs in flight (steps and
// seconds of their attempts so far, once together they have run `min_seconds`), else that of the
// runs done. Stages differ in speed (a damped consolidation, a shear, a densely sampled fork),
// and what runs now is the best guess of what runs next.
struct MeasuredRate {
    double steps_per_second = 0;  // 0: nothing measured yet
    std::int64_t particles = 0;   // the largest run measured
    bool from_running = false;
};

MeasuredRate measured_rate(const std::vector<db::RunRow>& runs, bool in_flight,
                           double min_seconds = 10);

// Seconds of wall time for `work` at `rate` steps per second per run with `slots` runs at once:
// the longer of the work shared out and its longest sequential chain.
double eta_seconds(const RemainingWork& work, double rate, int slots);

}  // namespace gouge::plan
