#pragma once
// Memory order that follows space: particles sorted by cell (cells of about the neighbour cutoff;
// X slowest, then Y, then Z fastest), so that the pair loop reads neighbours that sit close in
// memory and stay in cache. X slowest also makes each thread's contiguous share of particles an
// X slab: the threads then share only the particles at two small Y-Z interfaces (the slab faces),
// which matters because a cache line passed between the cores costs ~200 ns on this class of
// machine. In this study the grains move little relative to one another (1.2 L0
// of drive in a whole reference run), so one sort when the scene is built keeps the order good.
//
// Ids travel with their particles; call it before anything refers to particle indices (bonds,
// boundary sets, the pair list). Ties keep the current order, so the result is deterministic.

#include "core/box.hpp"
#include "core/particles.hpp"

#include <vector>

namespace gouge {

// The order: particle order[k] goes to place k.
std::vector<Index> spatial_order(const Particles& p, const Box& box, double cell);
// Moves particle order[k] to place k (every per-particle array, ids included).
void permute(Particles& p, const std::vector<Index>& order);
void sort_spatially(Particles& p, const Box& box, double cell);

}  // namespace gouge
