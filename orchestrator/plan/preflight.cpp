#include "plan/preflight.hpp"

#include "core/errors.hpp"
#include "domain/slabs.hpp"
#include "domain/subdomain.hpp"
#include "engine/simulation.hpp"
#include "io/scene_loader.hpp"
#include "plan/plan.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace gouge::plan {

double servo_gain_limit(const Simulation& sim, const std::string& set) {
    std::vector<bool> member(static_cast<size_t>(sim.p.size()), false);
    for (const BoundarySet& s : sim.sets)
        if (s.name == set)
            for (Index i : s.members) member[static_cast<size_t>(i)] = true;
    double k = 0;
    for (Index b = 0; b < sim.bonds.size(); ++b) {
        const auto i = static_cast<size_t>(sim.bonds.i[static_cast<size_t>(b)]);
        const auto j = static_cast<size_t>(sim.bonds.j[static_cast<size_t>(b)]);
        if (member[i] == member[j]) continue;
        const double scale =
            sim.ff.scaling == StiffnessScaling::radius
                ? (sim.p.radius[static_cast<Index>(i)] + sim.p.radius[static_cast<Index>(j)]) / 4.0
                : 1.0;
        k += sim.bonds.law.kr * scale;
    }
    return k > 0 ? 1.0 / (k * sim.dt) : std::numeric_limits<double>::infinity();
}

namespace {

// Every cell of pressure p against the servo's stability limit on its scene.
void check_servo_gains(const campaign::Spec& spec, double p, const Simulation& sim) {
    const double limit = servo_gain_limit(sim);
    for (const ShearCell& c : shear_cells(spec)) {
        if (c.pressure_mpa != p || c.servo_gain <= limit) continue;
        std::ostringstream what;
        what << spec.file << ": /shear/servo_gain"
             << (spec.shear.servo_gain_per_cell ? " (\"auto\")" : "") << ": the reference at " << p
             << " MPa, V = " << c.velocity << " gets gain " << c.servo_gain
             << ", past the servo's stability limit on this scene, " << limit
             << " (gain k dt <= 1: docs/reference/campaign.md): "
             << (spec.shear.servo_gain_per_cell ? "set /shear/servo_gain_max at or below it"
                                                : "give a smaller gain");
        throw ConfigError(what.str());
    }
}

// The layer of `sim` split into `ranks` slabs, as a run spread over them would be split.
void check_slabs(const campaign::Spec& spec, const Simulation& sim, int ranks) {
    if (ranks <= 1) return;
    const auto x = sim.p.x.row(0);
    try {
        (void)domain::make_slabs(sim.box, x.minCoeff(), x.maxCoeff(), ranks, domain::halo_of(sim));
    } catch (const ConfigError& e) {
        throw ConfigError(spec.file + ": --ranks-per-run " + std::to_string(ranks) + ": " +
                          e.what());
    }
}

}  // namespace

void check_scenes_load(const campaign::Spec& spec, std::ostream& log, int ranks_per_run) {
    bool warned = false;  // the same step and particles at every pressure: warn once
    std::int64_t particles = 0;
    for (const double p : spec.pressures_mpa) {
        LoadedScene loaded = load_scene(consolidation_scene(spec, p), spec.file, spec.scene_folder);
        if (spec.skin > 0) loaded.sim.skin = spec.skin;  // --skin: every stage's (not built yet)
        const std::string warning = check_time_step(loaded.sim, loaded.dt_safety, spec.file);
        if (!warning.empty() && !warned) log << warning << "\n";
        warned = warned || !warning.empty();
        check_servo_gains(spec, p, loaded.sim);
        check_slabs(spec, loaded.sim, ranks_per_run);
        particles = static_cast<std::int64_t>(loaded.sim.p.size());
    }
    const PlannedWork w = planned_work(spec, particles);
    char line[240];
    std::snprintf(line, sizeof line,
                  "[info] planned: %lld runs, at most %.3g particle-steps (consolidations at "
                  "their max_time), %.3g of them in references\n",
                  static_cast<long long>(w.runs), w.particle_steps, w.reference_particle_steps);
    log << line;
}

PlannedWork planned_work(const campaign::Spec& spec, std::int64_t particles) {
    PlannedWork w;
    const double dt = time_step(spec);
    const double n = static_cast<double>(particles);
    const double perturbed = (run_end(spec, 0.0) + spec.vibration.fork_lead) / dt * n;
    for (const db::RunRow& r : plan_runs(spec)) {
        ++w.runs;
        if (r.kind == "consolidate") w.particle_steps += spec.consolidation.max_time / dt * n;
        if (r.kind == "perturbed") w.particle_steps += perturbed;
        if (r.kind != "reference") continue;
        const ShearCell c =
            shear_cell(spec, r.pressure_mpa, r.velocity.value_or(spec.shear.velocity));
        const double steps = std::round(c.duration / dt) * n;
        w.particle_steps += steps;
        w.reference_particle_steps += steps;
    }
    return w;
}

}  // namespace gouge::plan
