#pragma once
// A run spread over the ranks of a communicator, slab by slab along X (domain/slabs.hpp): the
// hooks of engine/partition.hpp for one rank's Simulation (domain/subdomain.hpp).
//
// Each step: the ghosts take their owners' position, velocity and spin from the neighbouring
// ranks; a set's force (for its servo, or a tethered set's anchors) is summed over its members in
// the whole run's order from every rank's terms; the verdicts after the drift (a blow-up, a
// rebuild, a stop) are agreed by one reduction. At a rebuild particles move to the rank that now
// owns them with the contact history of their pairs, and each rank sends its neighbours the
// particles within their halo (the two phases of LAMMPS' exchange and borders). A sample gathers
// the owned state in the whole run's order and evaluates the observables of the whole run.
//
// Every rank keeps the whole run's static data: the particles' radius, mass and kind, the bonds,
// the sets' members and reference positions (O(N) per rank; docs/scaling.md).

#include "domain/subdomain.hpp"
#include "engine/partition.hpp"

#include <mpi.h>

#include <functional>
#include <string>

namespace gouge::domain {

class SlabPartition final : public Partition {
public:
    // `whole` is the prepared whole run, the same on every rank of `comm`; `local` becomes this
    // rank's part of it.
    SlabPartition(MPI_Comm comm, const Simulation& whole, const Slabs& slabs, Simulation& local);

    StepVerdict agree(const StepVerdict& mine) override;
    void exchange(Simulation& sim) override;
    void rebuild(Simulation& sim) override;
    Vec3 set_force(const Simulation& sim, int s) override;
    Vec3 member_displacement(const Simulation& sim, int s, Index& members) override;
    std::vector<double> sample(const Simulation& sim) override;
    double smallest_radius() const override;
    const Particles& whole_particles() const override { return whole_; }
    Simulation whole(const Simulation& sim) override;
    bool writes_files() const override { return sub_.rank == 0; }

    const Subdomain& subdomain() const { return sub_; }
    std::int64_t migrations() const { return migrations_; }  // particles that left this rank
    MPI_Comm comm() const { return comm_; }
    // The whole run's state gathered from every rank (collective): particles and sets with their
    // current state, for a checkpoint or a test.
    void gather_state(const Simulation& sim, Particles& whole, std::vector<BoundarySet>& sets);

private:
    // Throws on every rank when any rank has a problem (its own message where it has one), so
    // that no rank waits for a message that a failed rank will not send.
    void fail_together(const std::string& problem);
    // The sum over set s's members, in the whole run's order, of term(k, l) for its member k at
    // local index l, from the members each rank owns (collective).
    Vec3 member_sum(const Simulation& sim, int s,
                    const std::function<Vec3(size_t k, Index l)>& term);

    MPI_Comm comm_;
    Subdomain sub_;
    Particles whole_;                // the whole run's particles (the static columns hold)
    Bonds bonds_;                    // the whole run's bonds
    std::vector<BoundarySet> sets_;  // the whole run's sets (members as global indices)
    std::int64_t migrations_ = 0;
};

// This rank's part of the prepared whole run `whole` (the same on every rank of `comm`), split
// into one slab per rank with the halo 2 r_max + skin, its partition attached. Throws
// ConfigError when the layer cannot be split so (more ranks than slabs one halo wide) or when
// the run integrates with velocity Verlet.
Simulation spread(MPI_Comm comm, const Simulation& whole);

}  // namespace gouge::domain
