#pragma once
// One simulated system and its step loop: forces, integration, prescribed boundaries, pair-list
// upkeep, blow-up detection and sampling. Time is step * dt, never accumulated.

#include "boundary/boundary_set.hpp"
#include "contact/bonds.hpp"
#include "contact/force_field.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "engine/partition.hpp"
#include "integrate/integrator.hpp"
#include "neighbor/pair_list.hpp"
#include "observe/observables.hpp"
#include "observe/series.hpp"
#include "scene/paper_parameters.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace gouge {

// Two time scales of a scene. `critical_dt`, the single-contact sqrt(m/k) of the lightest, stiffest
// particle, is the scale the scene's dt_safety multiplies. `estimate_dt` is where an explicit
// integrator (limit dt < 2/omega) could fail by the bound omega^2 = Z k / m for a particle held by
// Z springs of stiffness k, times 1 + m r^2 / I = 3.5 for a particle that rotates (its spin
// against its contacts' tangential springs), with Z the larger of a dense packing's coordination
// (nominal_coordination) and the particle's bond count. Prescribed particles are left out of it.
// It is a pessimistic bound: docs/results/fidelity.md, "Stability", measures where runs really
// fail.
struct StabilityEstimate {
    double critical_dt = 0.0;  // min over particles of sqrt(m / k_max)
    Id particle = -1;          // where it is reached
    double mass = 0.0, stiffness = 0.0;
    double estimate_dt = 0.0;  // min over free particles of 2 / omega (above)
    Id estimate_particle = -1;
    int coordination = 0;  // the Z used there
    bool rotates = false;  // whether the rotation factor applied there
};
inline constexpr int nominal_coordination = 6;

class Simulation {
public:
    Particles p;
    Box box;
    ForceField ff;
    Bonds bonds;
    PairList pairs;
    ForceWorkspace ws;
    std::vector<BoundarySet> sets;
    ObservableConfig observe;
    Series series{observable_names()};

    Integrator integrator = Integrator::symplectic_euler;
    double dt = paper::dt;
    double skin = 0.1;
    std::int64_t step = 0;
    std::int64_t sample_every = 100;
    std::vector<std::pair<double, double>> dense_windows;  // sample every step inside these
    bool forces_current = false;  // p.f holds the forces of the current state (velocity Verlet)
    // Symplectic Euler runs each step as one parallel region (forces, sample, kick, drift,
    // check); false runs the stages one after the other: the same bits, slower (for the test
    // that holds them equal).
    bool fuse_steps = true;
    // A rank's part of a run spread over ranks (solver/domain/subdomain.hpp): per particle, 1 for
    // a ghost, whose pairs with other ghosts the list leaves out. Empty for a whole run.
    std::vector<std::uint8_t> ghosts;
    // The rank's hooks into the step loop (engine/partition.hpp); null for a whole run.
    std::shared_ptr<Partition> partition;

    double time() const { return static_cast<double>(step) * dt; }
    // The whole run's particles: this process's, or every rank's when spread over ranks (their
    // static columns: radius, mass, kind, id).
    const Particles& whole_particles() const;

    StabilityEstimate stability() const;
    // Builds the pair list (from `x_at_build` if given, for an exact restart), places the boundary
    // sets and, for velocity Verlet on a fresh start, evaluates the initial forces. Bonds within a
    // set without internal forces are removed here.
    void prepare(const Mat3X* x_at_build = nullptr);
    // prepare() for the particles as they are, no set placed: the exclusions and the pair list
    // (for a rank's part of a run spread over ranks, whose sets' motion may have been changed
    // since they were placed: a fork's drive patch moves them at the next step, as in the whole
    // run).
    void build_lists(const Mat3X* x_at_build = nullptr);
    // Advances `steps` steps. Throws NumericalError on blow-up (the state is then not valid).
    void advance(std::int64_t steps,
                 const std::function<void(const Simulation&)>& progress = nullptr);
    int set_index(const std::string& name) const;
    // Rebuilds the pair list now (keeping the contact history); normally automatic.
    void rebuild_pairs();
    // Sets the pair list's skin, rebuilding a built list at once. The skin is a speed setting
    // only: every touching pair is in the list at any skin, and a particle sums its touching
    // pairs in one order, so a run gives the same bits at any skin (a smaller one lists fewer
    // pairs that do not touch and rebuilds more often; test Skin.*).
    void set_skin(double s);

private:
    PairExclusions exclusions;  // bonded pairs and rigid bodies, computed once in prepare()
    // Places the anchors of the tethered sets for the current positions and time, into
    // ff.tethers: before every force evaluation.
    void anchor_tethers();
    // Advances every set's servo from its total force (summed over ranks when partitioned).
    void update_all_servos();
    void sample();
    void sample_final_state();
    bool dense(double t) const;
    void check_and_maybe_rebuild();
    void fused_euler_step(bool take_sample);
    // Symplectic Euler's stages one after the other, up to the placing of the sets (the check
    // and the rebuild follow): the same bits as the fused step, slower.
    void unfused_euler_step(bool take_sample);
    // One symplectic Euler step of a rank's part of a run spread over ranks: the unfused
    // sequence, with the ghosts exchanged after the drift and the verdicts agreed.
    void partitioned_euler_step(bool take_sample);
    bool stop_agreed = false;  // the last verdict's stop (a run spread over ranks)
    [[noreturn]] void report_blow_up() const;
    // Set by advance() for its steps:
    std::vector<Index> prescribed;  // particles with inv_mass = 0, placed by their boundary set
    double speed_limit = 0.0;       // blow-up limit: 5% of the smallest radius per step
};

}  // namespace gouge
