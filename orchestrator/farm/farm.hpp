#pragma once
// Where jobs run: a pool of local worker threads (--jobs N), or MPI worker ranks under mpirun
// (rank 0 schedules and writes the database; ranks 1..K-1 execute). Both look the same to the
// scheduler: submit a job to a free slot, collect events.

#include "campaign/spec.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <vector>

namespace gouge::farm {

class Farm {
public:
    virtual ~Farm() = default;
    virtual int slots() const = 0;  // jobs that can run at once
    virtual int busy() const = 0;   // jobs running now
    virtual void submit(const nlohmann::json& job) = 0;
    // Events since the last call; waits up to `seconds` for the first one.
    virtual std::vector<nlohmann::json> events(double seconds) = 0;
    virtual void shutdown() = 0;  // after the last job: stop the workers
    // A stop signal reached the scheduler: ask the jobs in flight to stop between steps (they
    // report `interrupted`). Local jobs see the process's own stop flag: nothing to do.
    virtual void interrupt() {}
    virtual std::string describe() const = 0;
};

std::unique_ptr<Farm> local_farm(const campaign::Spec& spec, int jobs, int threads_per_job);

}  // namespace gouge::farm
