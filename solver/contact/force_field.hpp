#pragma once
// Everything that produces forces: pair contacts (one material per pair of kinds), bonds, walls
// and optional viscous damping; and the loops that evaluate them.
//
// Determinism: each pair's and each bond's force is computed on its own (in parallel), then every
// particle sums its own contributions in a fixed order (owned pairs, pairs where it is the partner,
// bonds, walls, damping). No atomics, no thread-order reductions: the result is bit-for-bit the
// same at any thread count.

#include "contact/bonds.hpp"
#include "contact/elastic_wall.hpp"
#include "contact/hooke_cundall_strack.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/pair_list.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

// Stiffness convention (SPEC §3): literal constants, or ESyS-Particle's radius scaling
// (pair k = K (ri + rj) / 4, wall k = pi r K).
enum class StiffnessScaling : std::uint8_t { none, radius };

// State of a pair at the last evaluation, for the observables.
enum class PairState : std::uint8_t { apart = 0, sticking = 1, slipping = 2 };

struct ForceField {
    std::array<HookeCundallStrack, kind_count * kind_count> material{};  // by material_row()
    std::array<std::string, kind_count * kind_count> law_name{};         // as the scene named it
    std::vector<ElasticWall> walls;
    StiffnessScaling scaling = StiffnessScaling::none;
    double damping = 0.0;  // viscous drag coefficient nu: F = -nu m v, M = -nu I w

    void set_material(Kind a, Kind b, const HookeCundallStrack& law, const std::string& name);
    // Largest stiffness a particle of this kind can feel from one contact (for the stable dt).
    double max_stiffness(Kind k, double radius, double rmax, const Bonds& bonds) const;
};

// Per-pair results of the last evaluation (kept for observables and the gather).
struct ForceWorkspace {
    Mat3X pair_force;     // force on the owner i
    Mat3X pair_torque_i;  // torque on the owner
    Mat3X pair_torque_j;  // torque on the partner
    std::vector<PairState> pair_state;
    Mat3X bond_force;  // force on bond end i
};

// Evaluates all forces at the current positions and velocities into p.f and p.torque.
// Updates the contact history in `pairs` (shear springs advance by v_t * dt).
void compute_forces(Particles& p, const ForceField& ff, const Bonds& bonds, PairList& pairs,
                    double dt, ForceWorkspace& ws);

}  // namespace gouge
