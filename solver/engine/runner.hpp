#pragma once
// Runs a prepared simulation for a number of steps with the chores around it: checkpoints at
// given times or every interval, a progress line on stderr, and the final run file. Used by
// `dem run` and by the campaign's workers.

#include "engine/simulation.hpp"
#include "io/run_file.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gouge {

struct RunRequest {
    std::int64_t steps = 0;
    std::string out;                         // final run file ("" = none)
    std::string checkpoint_prefix;           // checkpoints go to <prefix>_<step>.h5
    double checkpoint_every = 0.0;           // t0; 0 = never
    std::vector<double> checkpoint_at;       // absolute times
    double progress_seconds = 5.0;           // a progress line at most this often; <= 0: none
    std::string label = "run";               // names the run in progress lines
    // Called after each checkpoint is written (path, step); for orchestration.
    std::function<void(const std::string&, std::int64_t)> on_checkpoint;
};

struct RunSummary {
    std::int64_t steps = 0;
    double seconds = 0.0;
    double particle_steps_per_second = 0.0;
    std::vector<std::string> checkpoints;
};

RunSummary execute_run(Simulation& sim, const nlohmann::json& scene, const Provenance& prov,
                       const RunRequest& req);

std::string checkpoint_path(const std::string& prefix, std::int64_t step);

}  // namespace gouge
