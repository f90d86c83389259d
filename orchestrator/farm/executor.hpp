#pragma once
// Executes one job of the stage graph (in a worker thread or an MPI worker rank). A job travels
// as JSON so that it crosses process boundaries unchanged; farm/jobs.hpp has its types and the
// one reading and writing of their fields.
//
// Events sent back: {"event": "progress", "job": ..., "progress": 0..1, "checkpoint": path?}
// and a final {"event": "done", ...result}, {"event": "failed", "error": line, "transient": b}
// or {"event": "interrupted"} (a stop signal), each carrying the job's fields.

#include "campaign/spec.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <functional>

namespace gouge::farm {

using Emit = std::function<void(const nlohmann::json& event)>;

// Where a job's run executes: whole in this process, or spread over a group of MPI ranks that
// all execute the same job (farm/mpi_farm.cpp). Each rank calls exactly one of the two, once
// per job, so that a rank that failed to prepare the run never leaves the others waiting.
class Placement {
public:
    virtual ~Placement() = default;
    // The prepared whole run becomes this rank's part of it (collective over the group). Throws
    // when another rank of the group failed to prepare it.
    virtual void place(Simulation& sim) = 0;
    // This rank failed before it could place the run (collective over the group).
    virtual void failed_before_placing(const std::string& error) = 0;
};

// The whole run in this process.
Placement& whole_run_here();

// Runs the job to completion; never throws (failures become a "failed" event).
void execute_job(const campaign::Spec& spec, const nlohmann::json& job, int threads,
                 const Emit& emit, Placement& placement = whole_run_here());

}  // namespace gouge::farm
