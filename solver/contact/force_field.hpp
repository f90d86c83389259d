#pragma once
// Everything that produces forces: pair contacts (one material per pair of kinds), bonds, walls,
// tethers and optional damping; and the loops that evaluate them.
//
// Determinism: each pair's and each bond's force is computed on its own. A particle's force is
// always summed in one order: its partner shares (the pairs where it is the partner, ascending),
// plus its owner sum (its own pairs, in pair order), then its bonds, the walls, its tether and the
// damping.
// On several threads the partner shares are stored per pair and summed by each particle after a
// barrier; on one thread they are summed as the pairs are evaluated (the same additions in the
// same order, without the per-pair arrays). No atomics, no thread-order reductions: the result is
// bit-for-bit the same at any thread count.

#include "contact/bonds.hpp"
#include "contact/elastic_wall.hpp"
#include "contact/hooke_cundall_strack.hpp"
#include "contact/tether_spring.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/pair_list.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

// Stiffness convention (docs/reference/units.md): literal constants, or ESyS-Particle's radius
// scaling (pair k = K (ri + rj) / 4, wall k = pi r K).
enum class StiffnessScaling : std::uint8_t { none, radius };

// State of a pair at the last evaluation, for the observables.
// `unknown` (after a rebuild) only tells the next evaluation that the pair's stored history and
// partner share may be nonzero; an evaluation always leaves one of the other three.
enum class PairState : std::uint8_t { apart = 0, sticking = 1, slipping = 2, unknown = 3 };

struct ForceField {
    std::array<HookeCundallStrack, kind_count * kind_count> material{};  // by material_row()
    std::array<std::string, kind_count * kind_count> law_name{};         // as the scene named it
    std::vector<ElasticWall> walls;
    // At most one per particle. Set before every evaluation by the simulation from its tethered
    // boundary sets (their anchors move with the set's motion).
    std::vector<Tether> tethers;
    StiffnessScaling scaling = StiffnessScaling::none;
    double damping = 0.0;  // viscous drag coefficient nu: F = -nu m v, M = -nu I w
    // Cundall's local damping alpha: each component of F (M) loses alpha |F_c| against the
    // sign of v_c (w_c), nothing at rest; after the viscous drag.
    double local_damping = 0.0;

    void set_material(Kind a, Kind b, const HookeCundallStrack& law, const std::string& name);
    // Largest stiffness a particle of this kind can feel from one contact (for the stable dt).
    double max_stiffness(Kind k, double radius, double rmax, const Bonds& bonds) const;
};

// Per-pair results of the last evaluation (kept for observables and the gather).
// An open pair's history and partner share are zero; the evaluation skips open pairs and zeroes
// only those that were touching at the previous evaluation (pair_state says which).
struct ForceWorkspace {
    Mat3X partner_force;       // force on the partner j of each pair (several threads)
    Mat3X partner_torque;      // torque on the partner j (several threads)
    Mat3X partner_sum_force;   // per particle: the sum of its partner shares (one thread; zero
                               // between evaluations: the gather zeroes what it read)
    Mat3X partner_sum_torque;  // per particle (one thread)
    std::vector<PairState> pair_state;
    Mat3X bond_force;             // force on bond end i
    bool direct = false;          // this evaluation sums partner shares as it goes (one thread)
    std::int64_t sized_for = -1;  // PairList::builds the per-pair arrays belong to
};

// Evaluates all forces at the current positions and velocities into p.f and p.torque.
// Updates the contact history in `pairs` (shear springs advance by v_t * dt).
void compute_forces(Particles& p, const ForceField& ff, const Bonds& bonds, PairList& pairs,
                    double dt, ForceWorkspace& ws);

// The phases of compute_forces, for a step loop that fuses them with other per-particle work in
// one parallel region:
//   size_workspace (outside the region, which then must run omp_get_max_threads() threads or
//   one); then every thread calls pair_and_bond_phase; a barrier; then gather_particles over
//   ranges that cover every particle once, in any partition (e.g. static_share).
// pair_and_bond_phase leaves each owner's own sum in p.f / p.torque and ends without a barrier.
void size_workspace(const PairList& pairs, const Bonds& bonds, Index n, ForceWorkspace& ws);
void pair_and_bond_phase(Particles& p, const ForceField& ff, const Bonds& bonds, PairList& pairs,
                         double dt, ForceWorkspace& ws);
// Particles [lo, hi): partner shares + own sum, bonds, walls, tethers, damping, into p.f /
// p.torque. On one thread it zeroes the partner sums it read, for the next pair phase.
void gather_particles(Index lo, Index hi, Particles& p, const ForceField& ff, const Bonds& bonds,
                      const PairList& pairs, ForceWorkspace& ws);

}  // namespace gouge
