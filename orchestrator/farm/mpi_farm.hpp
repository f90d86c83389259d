#pragma once
// The MPI farm: rank 0 is the scheduler (it alone writes the database), ranks 1..K-1 are workers
// that execute one job at a time and send every event back. A worker's failure is an event, never
// an MPI_Abort: the campaign records it and goes on.

#include "farm/farm.hpp"

namespace gouge::farm {

// On rank 0 with K > 1 ranks: the farm of the K - 1 workers.
std::unique_ptr<Farm> mpi_farm(int ranks, int threads_per_job);
// On ranks > 0: executes jobs until rank 0 says stop.
void mpi_worker_loop(const campaign::Spec& spec, int threads_per_job);

}  // namespace gouge::farm
