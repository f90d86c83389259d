#pragma once
// The stage graph of a campaign: consolidate (once per pressure) -> reference shear -> fork points
// (checkpoints at t' - fork_lead) -> perturbed runs (every vibration time x amplitude, the
// amplitude-0 control first) -> measures. Runs are rows of the database, identified by the hash
// of their canonical parameters; fork points are derived jobs.

#include "campaign/spec.hpp"
#include "db/store.hpp"
#include "plan/shear_cells.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace gouge::plan {

std::vector<db::RunRow> plan_runs(const campaign::Spec& spec);

// The campaign's time step: its scene's run.dt, else the paper's (scene/paper_parameters.hpp).
double time_step(const campaign::Spec& spec);
// A confining pressure in model stress units (scene/paper_parameters.hpp: paper::mpa per MPa).
double model_stress(double pressure_mpa);

// Folder layout of a campaign.
struct Layout {
    std::string dir;
    std::string db() const { return dir + "/campaign.db"; }
    std::string spec() const { return dir + "/campaign.json"; }
    std::string lock() const { return dir + "/.lock"; }
    std::string run_dir(const std::string& id) const { return dir + "/runs/" + id.substr(0, 16); }
    std::string run_file(const std::string& id) const { return run_dir(id) + "/run.h5"; }
    std::string checkpoint_prefix(const std::string& id) const { return run_dir(id) + "/cp"; }
    std::string fork_file(const std::string& ref_id, int index) const {
        return dir + "/forks/" + ref_id.substr(0, 16) + "_" + std::to_string(index) + ".h5";
    }
    std::string relative(const std::string& path) const;
    std::string absolute(const std::string& rel) const;
};

// A reference's checkpoints on disk (cp_<step>.h5 in its run folder), by time.
std::map<double, std::filesystem::path> reference_checkpoints(const campaign::Spec& spec,
                                                              const Layout& layout,
                                                              const std::string& reference);

// The scene of a consolidation run at pressure p (servos on both outer sheets, settle rule).
nlohmann::json consolidation_scene(const campaign::Spec& spec, double pressure_mpa);
// The patch that turns a consolidated state into the reference shear: of a cell (its speed and
// servo gain), or of the campaign's one speed at pressure p.
nlohmann::json shear_patch(const campaign::Spec& spec, const ShearCell& cell);
nlohmann::json shear_patch(const campaign::Spec& spec, double pressure_mpa);
// The patch of a perturbed run: the substrate's outer sheet vibrates, W and the extension after it
// sampled at every step; twin k > 0 (amplitude 0) also gets the nudge of twin_nudge(spec, k).
nlohmann::json vibration_patch(const campaign::Spec& spec, double amplitude, double t_prime,
                               int twin = 0);
nlohmann::json twin_nudge(const campaign::Spec& spec, int twin);
double window_begin(const campaign::Spec& spec, double t_prime);
double window_end(const campaign::Spec& spec, double t_prime);
// End of a perturbed run: W's end plus the extension.
double run_end(const campaign::Spec& spec, double t_prime);
// The reference's extra checkpoints for the forks (absolute times after shear_start, before its
// end; empty without shear.fork_checkpoint_every).
std::vector<double> fork_checkpoint_times(const campaign::Spec& spec, double shear_start);
// The same for a reference shearing `duration` t0 (a cell's).
std::vector<double> fork_checkpoint_times(const campaign::Spec& spec, double shear_start,
                                          double duration);
// The catch-up interval of a fork: the spacing of the reference checkpoints it can start from.
double checkpoint_spacing(const campaign::Spec& spec);

}  // namespace gouge::plan
