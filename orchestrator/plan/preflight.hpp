#pragma once
// Before a campaign sets up its folder or runs anything: each pressure's consolidation scene is
// built and put through the solver's checks (the scene loader's, the time-step guard), so a scene
// that the first run would refuse is refused at once, as bad input (ConfigError, exit 2), and not
// as a failed run. A step past the pessimistic estimate that the guard accepts is warned on LOG.

#include "campaign/spec.hpp"

#include <ostream>

namespace gouge::plan {

void check_scenes_load(const campaign::Spec& spec, std::ostream& log);

}  // namespace gouge::plan
