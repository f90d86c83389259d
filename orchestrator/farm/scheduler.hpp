#pragma once
// The campaign's scheduler: asks the stages (farm/stages.hpp) what is ready, submits their jobs
// to the farm while it has free slots, and records each event in the database (it is the only
// writer). Re-running it on a folder resumes: done runs are skipped, interrupted runs restart
// from their last checkpoint.

#include "campaign/spec.hpp"
#include "db/store.hpp"
#include "farm/farm.hpp"
#include "farm/study.hpp"
#include "plan/plan.hpp"

#include <nlohmann/json.hpp>

#include <ostream>

namespace gouge::farm {

// How a campaign ended: its runs by state, and its cost against the naive campaign (every
// perturbed run sheared from the consolidated state).
struct CampaignTotals {
    int done = 0, failed = 0, not_run = 0;
    double naive_particle_steps = 0, particle_steps = 0;
};

CampaignTotals run_campaign(const campaign::Spec& spec, const plan::Layout& layout,
                            db::Store& store, Farm& farm, std::ostream& log);

// The scheduler's steps, for its tests: submit what is ready while the farm has free slots, and
// record one event of the farm.
void submit_ready_jobs(Study& study, Farm& farm);
void record_event(Study& study, const nlohmann::json& event);
// The totals of the rows as they are now.
CampaignTotals tally(const Study& study);

}  // namespace gouge::farm
