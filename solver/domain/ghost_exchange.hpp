#pragma once
// The per-step traffic of a run spread over ranks: each rank sends the state that its neighbours'
// ghosts of its particles need for their forces (position, velocity, angular velocity: radius,
// mass and kind do not change), and receives its own ghosts'. The values are copied, never
// computed, so a ghost is its owner's particle to the bit.

#include "domain/subdomain.hpp"

#include <mpi.h>

namespace gouge::domain {

// Overwrites every ghost's x, v and w with its owner's. Collective over the neighbours.
void exchange_ghosts(MPI_Comm comm, const Subdomain& sub, Particles& p);

// The owned columns of a per-particle array of every rank, in the whole run's order, on every
// rank: the array the one-rank run would hold. Collective.
Mat3X gather_owned(MPI_Comm comm, const Subdomain& sub, const Mat3X& local);

}  // namespace gouge::domain
