#pragma once
// Before a campaign sets up its folder or runs anything: each pressure's consolidation scene is
// built and put through the solver's checks (the scene loader's, the time-step guard), so a scene
// that the first run would refuse is refused at once, as bad input (ConfigError, exit 2), and not
// as a failed run. A step past the pessimistic estimate that the guard accepts is warned on LOG.
// Every reference's shear servo gain is checked against the servo's stability limit on the scene
// (servo_gain_limit), and the planned work is logged (planned_work). With runs spread over
// `ranks_per_run` ranks (campaign run --ranks-per-run), a layer too short for that many slabs is
// refused too, with the numbers.

#include "campaign/spec.hpp"

#include <cstdint>
#include <ostream>

namespace gouge {
struct Simulation;
}

namespace gouge::plan {

void check_scenes_load(const campaign::Spec& spec, std::ostream& log, int ranks_per_run = 1);

// The shear servo moves the driver's outer sheet by gain * e * dt a step, which changes the force
// error e by k times that, k the stiffness tying the sheet to the rest (the bonds from its members
// to other particles, the upper bound of what it pushes on): it converges without overshoot for
// gain k dt <= 1. This is 1 / (k dt), in L0 / (t0 force); infinite without such bonds.
double servo_gain_limit(const Simulation& sim, const std::string& set = "driver_outer");

struct PlannedWork {
    std::int64_t runs = 0;
    double particle_steps = 0;            // consolidations counted at their max_time
    double reference_particle_steps = 0;  // of which the references
};
// The campaign's planned runs at their planned lengths, for `particles` particles.
PlannedWork planned_work(const campaign::Spec& spec, std::int64_t particles);

}  // namespace gouge::plan
