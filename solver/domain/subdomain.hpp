#pragma once
// One rank's part of a run spread over ranks: its slab's particles (owned) and the ghosts within
// the halo of its faces, as a Simulation of its own, with the map back to the whole run.
//
// Exactness rests on one order. The local arrays hold owned particles and ghosts interleaved in
// ascending global index (the particle's array position in the one-rank run, which the spatial
// sort fixed when the scene was built); local bonds keep the global bond order; a ghost keeps its
// unshifted coordinates, so every pair gets the periodic shift of the one-rank list, from the same
// expression. A particle's force is summed over its pairs in ascending partner and owner order,
// then its bonds in ascending bond order (contact/force_field.hpp): the local order is the global
// order restricted to what the rank holds, so each owned particle's force has the one-rank bits.
// The rank evaluates every pair and bond with an owned end (the pairs of two ghosts are left out
// of its list), so a pair across a face is evaluated on both ranks, with the same inputs and the
// same history: both copies stay equal.

#include "domain/slabs.hpp"
#include "engine/simulation.hpp"

#include <cstdint>
#include <vector>

namespace gouge::domain {

// The ranks this rank exchanges ghosts with, each once, and which particles go each way.
struct Neighbour {
    int rank = -1;
    std::vector<Index> send;     // local indices of owned particles that are ghosts there
    std::vector<Index> receive;  // local indices of the ghosts it owns, in its send order
};

struct Subdomain {
    Slabs slabs;
    int rank = 0;
    Index whole_count = 0;            // particles in the whole run
    std::vector<Index> global;        // local index -> global index, ascending
    std::vector<std::uint8_t> ghost;  // per local particle: 1 for a ghost
    std::vector<Neighbour> neighbours;

    Index local_count() const { return static_cast<Index>(global.size()); }
    bool owns(Index local) const { return ghost[static_cast<size_t>(local)] == 0; }
};

// The rank's part of `whole`, a prepared Simulation that every rank holds whole (as loaded, or
// restarted from a run file): ownership and ghosts from the positions of its last pair-list build
// (so every pair that can touch before the next build has both ends on the rank), the pair list
// built from those positions with `whole`'s contact history, the bonds with an owned end, the
// boundary sets' members that the rank holds. The series and run control are copied as they are.
// Throws NumericalError when a bond with an owned end has its other end out of reach (a bond
// longer than the halo: the layer has blown up).
Simulation split(const Simulation& whole, const Slabs& slabs, int rank, Subdomain& out);

// What a rank's part and the whole run share besides particles, bonds, sets and pairs: the box,
// the force field (its tethers are placed anew before each evaluation), the observables' setup,
// the series and the run control.
void copy_run_control(const Simulation& from, Simulation& to);
// The sets' motion and its state (the same on every rank) from `from` onto `to`, set by set.
void copy_motion_state(const std::vector<BoundarySet>& from, std::vector<BoundarySet>& to);

// The halo of a simulation: the pair list's cutoff, 2 r_max + skin.
double halo_of(const Simulation& whole);

// The pieces of a rank's Simulation taken from the whole run's, for the particles it holds
// (`local_of`: per global index, its local index or -1):
// the bonds with an owned end, in the whole run's bond order (NumericalError when such a bond's
// other end is not held: it reaches past the halo);
Bonds local_bonds(const Bonds& whole, const std::vector<Index>& local_of, const Subdomain& sub,
                  const Particles& local);
// the boundary sets with the members it holds (and their reference positions), their motion and
// state as in `whole`;
std::vector<BoundarySet> local_sets(const std::vector<BoundarySet>& whole,
                                    const std::vector<Index>& local_of);
// the contact history of `whole`'s pairs between two particles it holds, as a list in local
// indices to build the local list with.
PairList local_history(const PairList& whole, const std::vector<Index>& global,
                       const std::vector<Index>& local_of);

}  // namespace gouge::domain
