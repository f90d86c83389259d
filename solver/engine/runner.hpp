#pragma once
// Runs a prepared simulation for a number of steps with the chores around it: checkpoints at
// given times or every interval, a progress line on stderr, and the final run file. Used by
// `dem run` and by the campaign's workers.

#include "engine/simulation.hpp"
#include "io/run_file.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gouge {

// Ends a run early once the normal stress on a set has been within `tolerance` of `stress` and the
// kinetic energy per free particle below `kinetic_energy` for `hold` t0 (consolidation).
// At the step cap an unsettled run fails, unless accept_stress_at_limit: then a run whose normal
// stress is within tolerance at the cap ends normally, with a warning naming the kinetic energy
// (a frictionless layer at low load can creep under its servos for longer than any cap).
struct SettleRule {
    double stress = 0.0;           // target normal stress (model units)
    double tolerance = 0.01;       // relative
    double kinetic_energy = 1e-7;  // per gouge particle, M0 L0^2 / t0^2
    double hold = 0.05;            // t0
    bool accept_stress_at_limit = false;
};

struct RunRequest {
    std::int64_t steps = 0;
    std::string out;                    // final run file ("" = none)
    std::string checkpoint_prefix;      // checkpoints go to <prefix>_<step>.h5
    double checkpoint_every = 0.0;      // t0; 0 = never
    std::vector<double> checkpoint_at;  // absolute times
    double progress_seconds = 5.0;      // a progress line at most this often; <= 0: none
    std::string label = "run";          // names the run in progress lines
    std::optional<SettleRule> settle;   // stop early when settled (steps is then a cap)
    // Called after each checkpoint is written (path, step); for orchestration.
    std::function<void(const std::string&, std::int64_t)> on_checkpoint;
};

struct RunSummary {
    std::int64_t steps = 0;
    bool settled = false;
    double seconds = 0.0;
    double particle_steps_per_second = 0.0;
    std::vector<std::string> checkpoints;
};

RunSummary execute_run(Simulation& sim, const nlohmann::json& scene, const Provenance& prov,
                       const RunRequest& req);

std::string checkpoint_path(const std::string& prefix, std::int64_t step);

}  // namespace gouge
