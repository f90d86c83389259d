#pragma once
// What the scheduler's stages share while a campaign runs: the campaign, its folder and store,
// the runs' rows as last read, the jobs in flight, and per pressure the ids of its consolidation
// and reference and its vibration times once they are known.

#include "campaign/spec.hpp"
#include "db/store.hpp"
#include "observe/series.hpp"
#include "plan/plan.hpp"

#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace gouge::farm {

// The stages of one reference: its pressure and shear cell (speed, duration, servo gain; several
// per pressure in a study of several speeds, which share the pressure's consolidation).
struct PressureStages {
    double pressure_mpa = 0;
    size_t index = 0;  // in spec.pressures_mpa and spec.times
    plan::ShearCell cell;
    std::string consolidate, reference;
    bool times_known = false;         // all of them
    std::vector<double> t_prime;      // absolute; NaN: not known yet (picked online) or none found
    int decided = 0;                  // picked online: the parts decided so far
    bool checkpoints_pruned = false;  // once the reference is done and the times are known
    std::optional<Series> reference_series;  // the finished reference's, read once
};

class Study {
public:
    Study(const campaign::Spec& spec, const plan::Layout& layout, db::Store& store,
          std::ostream& log);

    const campaign::Spec& spec;
    const plan::Layout& layout;
    db::Store& store;
    std::ostream& log;
    std::map<std::string, db::RunRow> rows;  // by id, as last read from the store
    std::vector<PressureStages> pressures;
    std::set<std::string> in_flight;  // job keys (farm/jobs.hpp: job_key)
    std::map<std::string, int> fork_attempts;
    std::set<std::string> fork_failed;  // fork points given up (not retried in this process)

    void refresh();  // reads the rows again
    const db::RunRow& row(const std::string& id) const { return rows.at(id); }
    bool done(const std::string& id) const { return rows.at(id).state == "done"; }
    // The time the shear starts at: the end of the pressure's consolidation (NaN before).
    double shear_start(const PressureStages& ps) const;
    PressureStages* pressure_of_reference(const std::string& reference);
    const Series& reference_series(PressureStages& ps);  // of the finished reference
    // The perturbed runs of a reference's vibration time, and its control among them.
    std::vector<const db::RunRow*> perturbed_runs(const std::string& reference, int index) const;
    const db::RunRow* control(const std::string& reference, int index) const;
};

// The amplitude-0 run without a nudge: bit for bit the reference, and what the others are
// measured against.
bool is_control(const db::RunRow& r);
// A run continued to the reference's next slip (the clock advance).
bool continues_to_next_slip(const db::RunRow& r);

}  // namespace gouge::farm
