#pragma once
// Executes one job of the stage graph (in a worker thread or an MPI worker rank). A job is JSON so
// that it crosses process boundaries unchanged; it names its inputs and its output files.
//
//   {"kind": "consolidate", "run": id, "pressure": p, "out": path}
//   {"kind": "reference", "run": id, "pressure": p, "start": consolidated.h5, "resume": cp.h5|"",
//    "until": t_end, "out": path, "checkpoint_prefix": prefix}
//   {"kind": "fork", "reference": id, "index": i, "pressure": p, "start": consolidated.h5,
//    "checkpoints": [reference checkpoints], "fork_time": t, "out": fork.h5}
//   {"kind": "perturbed", "run": id, "start": fork.h5, "amplitude": A, "t_prime": t', "out": path}
//
// Events sent back: {"event": "progress", "job": ..., "progress": 0..1, "checkpoint": path?}
// and a final {"event": "done", ...result} or {"event": "failed", "error": line, "transient": b}.

#include "campaign/spec.hpp"

#include <nlohmann/json.hpp>

#include <functional>

namespace gouge::farm {

using Emit = std::function<void(const nlohmann::json& event)>;

// Runs the job to completion; never throws (failures become a "failed" event).
void execute_job(const campaign::Spec& spec, const nlohmann::json& job, int threads,
                 const Emit& emit);

}  // namespace gouge::farm
