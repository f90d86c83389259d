#pragma once
// How a rank's part of a run spread over ranks takes part in the step loop. Simulation calls
// these hooks where a whole run reads the whole system: the sums over a boundary set's members,
// the sample, the check after the drift, the pair-list rebuild. solver/domain implements them
// (domain/slab_partition.hpp); a whole run has none (Simulation::partition is null).

#include "core/particles.hpp"
#include "core/types.hpp"

#include <memory>
#include <vector>

namespace gouge {

class Simulation;
struct BoundarySet;

// What every rank of a run spread over ranks agrees on after each step's drift.
struct StepVerdict {
    bool failed = false;   // some rank's particle blew up
    bool rebuild = false;  // some rank's particle moved more than half the skin
    bool stop = false;     // some rank was asked to stop (a signal)
};

class Partition {
public:
    virtual ~Partition() = default;
    // The rank's own verdicts, agreed over every rank (collective).
    virtual StepVerdict agree(const StepVerdict& mine) = 0;
    // The ghosts take their owners' state (after the drift and the placing of the sets).
    virtual void exchange(Simulation& sim) = 0;
    // Particles go to the ranks that now own them, the ghosts are chosen again and the pair list
    // is built (instead of Simulation::rebuild_pairs).
    virtual void rebuild(Simulation& sim) = 0;
    // The force the rest of the system exerts on set `s`, summed in the whole run's order.
    virtual Vec3 set_force(const Simulation& sim, int s) = 0;
    // Sum over set `s`'s members of x - x0, in the whole run's order, and its member count: what
    // a tethered set's anchors are balanced from.
    virtual Vec3 member_displacement(const Simulation& sim, int s, Index& members) = 0;
    // The sample row of the whole run at the current state (collective).
    virtual std::vector<double> sample(const Simulation& sim) = 0;
    // The smallest radius of the whole run (the blow-up speed limit is 5 % of it per step).
    virtual double smallest_radius() const = 0;
    // The whole run's particles; their static columns (radius, mass, kind, id) hold.
    virtual const Particles& whole_particles() const = 0;
    // The whole run at the current state, gathered from every rank (collective): what a
    // checkpoint of the whole run holds, the same file whatever the rank count.
    virtual Simulation whole(const Simulation& sim) = 0;
    // Whether this rank writes the files and the progress lines (rank 0).
    virtual bool writes_files() const = 0;
};

}  // namespace gouge
