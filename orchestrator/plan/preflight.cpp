#include "plan/preflight.hpp"

#include "io/scene_loader.hpp"
#include "plan/plan.hpp"

namespace gouge::plan {

void check_scenes_load(const campaign::Spec& spec, std::ostream& log) {
    bool warned = false;  // the same step and particles at every pressure: warn once
    for (const double p : spec.pressures_mpa) {
        const LoadedScene loaded =
            load_scene(consolidation_scene(spec, p), spec.file, spec.scene_folder);
        const std::string warning = check_time_step(loaded.sim, loaded.dt_safety, spec.file);
        if (!warning.empty() && !warned) log << warning << "\n";
        warned = warned || !warning.empty();
    }
}

}  // namespace gouge::plan
