#pragma once
// Sums that give the same bits at any rank count. A floating-point sum depends on its order, and
// a reduction across ranks (MPI_Allreduce of doubles) adds partial sums in an order that depends
// on how many ranks there are. So every sum over particles that one rank forms serially (a set's
// force, the servo's load, K, the thickness) is formed instead from its terms gathered in their
// global order, the particles' 1-rank array positions, and summed serially on every rank.
// Integer counts, maxima and logical or may be reduced across ranks directly: they are exact in
// any order.

#include "core/types.hpp"

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace gouge::domain {

// Every rank's `width` values per key, on every rank, in ascending key order (the keys of all
// ranks together, ascending, are returned in `keys_out` when it is given). Keys must be distinct
// across the ranks; a repeated key throws std::logic_error (a particle owned twice). Collective:
// every rank of `comm` calls it.
std::vector<double> gather_in_order(MPI_Comm comm, const std::vector<std::int64_t>& keys,
                                    const std::vector<double>& values, int width,
                                    std::vector<std::int64_t>* keys_out = nullptr);

// The sum of 3-vectors in ascending key order, from zero: on every rank, the bits of the serial
// loop `s = 0; for k ascending: s += v[k]` of one rank holding them all. Collective.
Vec3 sum_in_order(MPI_Comm comm, const std::vector<std::int64_t>& keys,
                  const std::vector<Vec3>& values);

// Exact reductions, for what does not depend on order. Collective.
std::int64_t sum_counts(MPI_Comm comm, std::int64_t local);
std::int64_t max_over_ranks(MPI_Comm comm, std::int64_t local);
bool any_rank(MPI_Comm comm, bool local);

}  // namespace gouge::domain
