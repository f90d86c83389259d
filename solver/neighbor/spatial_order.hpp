#pragma once
// Memory order that follows space: particles sorted by cell (cells of about the neighbour cutoff;
// Y slowest, then Z, then X fastest), so that the pair loop reads neighbours that sit close in
// memory and stay in cache. In this study the grains move little relative to one another (1.2 L0
// of drive in a whole reference run), so one sort when the scene is built keeps the order good.
//
// Ids travel with their particles; call it before anything refers to particle indices (bonds,
// boundary sets, the pair list). Ties keep the current order, so the result is deterministic.

#include "core/box.hpp"
#include "core/particles.hpp"

namespace gouge {

void sort_spatially(Particles& p, const Box& box, double cell);

}  // namespace gouge
