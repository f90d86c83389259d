#pragma once
// The jobs of a campaign, one type per kind. A job crosses process boundaries (MPI) as JSON:
// to_json and job_from_json are the one place that knows its fields. Every job names its inputs
// and its output file; the executor (farm/executor.hpp) runs it, the scheduler's stages
// (farm/stages.hpp) build it and record its result.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace gouge::farm {

// Settles the gouge under the confining pressure (servos on both outer sheets).
struct ConsolidateJob {
    std::string run;
    double pressure_mpa = 0;
    std::string out;

    bool operator==(const ConsolidateJob&) const = default;
};

// The reference shear, from the consolidated state (or resumed from one of its checkpoints).
struct ReferenceJob {
    std::string run;
    double pressure_mpa = 0;
    std::string start, resume;          // consolidated state; checkpoint to resume from ("" none)
    double until = 0;                   // absolute time the shear ends at
    std::vector<double> checkpoint_at;  // the extra checkpoints for the forks
    std::string out, checkpoint_prefix;
    // The cell's driving speed and servo gain (0: the campaign's shear.velocity / servo_gain).
    double velocity = 0, servo_gain = 0;

    bool operator==(const ReferenceJob&) const = default;
};

struct ReferenceCheckpoint {
    std::string path;
    double time = 0;

    bool operator==(const ReferenceCheckpoint&) const = default;
};

// A fork point: the reference's state at fork_time = t' - fork_lead, advanced from the latest
// reference checkpoint at or before it (or from the start of shear).
struct ForkPointJob {
    std::string reference;
    int index = 0;  // the vibration time's index
    double pressure_mpa = 0;
    std::string start;  // the consolidated state, for a fork before the first checkpoint
    std::vector<ReferenceCheckpoint> checkpoints;
    double t_prime = 0, fork_time = 0;
    std::string out;

    bool operator==(const ForkPointJob&) const = default;
};

// A perturbed run: the fork point with the vibration (amplitude 0: the control, or a twin of it).
struct PerturbedJob {
    std::string run;
    double pressure_mpa = 0;
    std::string start;  // the fork point's state
    double amplitude = 0;
    int twin = 0;
    double t_prime = 0;
    int index = 0;
    std::string out;

    bool operator==(const PerturbedJob&) const = default;
};

// A perturbed run continued past its extension, until `margin` after the reference's next slip
// (when that slip comes within the horizon): the clock advance.
struct ClockAdvanceJob {
    PerturbedJob perturbed;
    std::optional<double> until;  // none: the reference slips too late, the run ends as usual

    bool operator==(const ClockAdvanceJob&) const = default;
};

using Job = std::variant<ConsolidateJob, ReferenceJob, ForkPointJob, PerturbedJob, ClockAdvanceJob>;

nlohmann::json to_json(const Job& job);
// Reads the job fields of a job or of an event about it (other fields are ignored). Throws
// ConfigError on an unknown kind.
Job job_from_json(const nlohmann::json& j);
// What names the job in the scheduler's bookkeeping and log: the run id, or "fork:<ref>:<i>".
std::string job_key(const Job& job);
// The run row the job makes (none for a fork point).
std::optional<std::string> job_run(const Job& job);

}  // namespace gouge::farm
