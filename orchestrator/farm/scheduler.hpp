#pragma once
// The campaign's scheduler: walks the stage graph, submits every job whose inputs are ready to the
// farm, and records each event in the database (it is the only writer). Re-running it on a
// folder resumes: done runs are skipped, interrupted runs restart from their last checkpoint.

#include "campaign/spec.hpp"
#include "db/store.hpp"
#include "farm/farm.hpp"
#include "plan/plan.hpp"

#include <ostream>

namespace gouge::farm {

struct Outcome {
    int done = 0, failed = 0, blocked = 0;
    double naive_particle_steps = 0, particle_steps = 0;  // cost against the naive campaign
};

Outcome run_campaign(const campaign::Spec& spec, const plan::Layout& layout, db::Store& store,
                     Farm& farm, std::ostream& log);

}  // namespace gouge::farm
