#pragma once
// Executes one job of the stage graph (in a worker thread or an MPI worker rank). A job travels
// as JSON so that it crosses process boundaries unchanged; farm/jobs.hpp has its types and the
// one reading and writing of their fields.
//
// Events sent back: {"event": "progress", "job": ..., "progress": 0..1, "checkpoint": path?}
// and a final {"event": "done", ...result}, {"event": "failed", "error": line, "transient": b}
// or {"event": "interrupted"} (a stop signal), each carrying the job's fields.

#include "campaign/spec.hpp"

#include <nlohmann/json.hpp>

#include <functional>

namespace gouge::farm {

using Emit = std::function<void(const nlohmann::json& event)>;

// Runs the job to completion; never throws (failures become a "failed" event).
void execute_job(const campaign::Spec& spec, const nlohmann::json& job, int threads,
                 const Emit& emit);

}  // namespace gouge::farm
