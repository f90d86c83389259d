#pragma once
// The MPI farm: rank 0 is the scheduler (it alone writes the database); ranks 1..K-1 are workers
// in groups, and each group executes one job at a time. A group of several ranks spreads its
// job's run over them (solver/domain); its first rank, the leader, receives the job, hands it to
// the others and sends every event back. A job's failure is an event, never an MPI_Abort: the
// campaign records it and goes on.

#include "farm/farm.hpp"

#include <vector>

namespace gouge::farm {

// The worker ranks of `mpirun -np K` with `--ranks-per-run R`: groups of R consecutive ranks
// from rank 1, and the (K - 1) mod R ranks left over each work alone.
struct WorkerGroups {
    int ranks_per_run = 1;
    std::vector<int> leaders;  // each group's first rank
    std::vector<int> sizes;    // each group's rank count
    // The group of world rank `rank` (> 0).
    size_t group_of(int rank) const;
};

// Throws ConfigError naming the numbers when K - 1 worker ranks cannot make one group of R.
WorkerGroups worker_groups(int ranks, int ranks_per_run);

// On rank 0: the farm of the worker groups (collective over MPI_COMM_WORLD with
// mpi_worker_loop: the groups' communicators are made here).
std::unique_ptr<Farm> mpi_farm(const WorkerGroups& groups, int threads_per_rank);
// On ranks > 0: executes jobs until rank 0 says stop.
void mpi_worker_loop(const campaign::Spec& spec, const WorkerGroups& groups, int threads_per_rank);

}  // namespace gouge::farm
