// The consolidation and reference stages (farm/stages.hpp).
#include "farm/stages.hpp"

#include <filesystem>

namespace gouge::farm {

namespace fs = std::filesystem;

std::vector<Job> consolidation_jobs(const Study& study, const PressureStages& ps) {
    const db::RunRow& con = study.row(ps.consolidate);
    if (con.state != "pending" || study.in_flight.count(con.id)) return {};
    return {ConsolidateJob{con.id, ps.pressure_mpa, study.layout.run_file(con.id)}};
}

std::vector<Job> reference_jobs(const Study& study, const PressureStages& ps) {
    const db::RunRow& ref = study.row(ps.reference);
    if (!study.done(ps.consolidate) || ref.state != "pending" || study.in_flight.count(ref.id))
        return {};
    const plan::Layout& layout = study.layout;
    const double shear_start = study.shear_start(ps);
    std::string resume = layout.absolute(ref.checkpoint);
    if (!resume.empty() && !fs::exists(resume)) resume.clear();
    return {ReferenceJob{ref.id, ps.pressure_mpa, layout.absolute(study.row(ps.consolidate).output),
                         resume, shear_start + ps.cell.duration,
                         plan::fork_checkpoint_times(study.spec, shear_start, ps.cell.duration),
                         layout.run_file(ref.id), layout.checkpoint_prefix(ref.id),
                         ps.cell.velocity, ps.cell.servo_gain}};
}

}  // namespace gouge::farm
