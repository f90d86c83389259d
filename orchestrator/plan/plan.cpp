#include "plan/plan.hpp"

#include "io/run_file.hpp"
#include "plan/shear_cells.hpp"
#include "scene/paper_parameters.hpp"

#include <filesystem>

namespace gouge::plan {

using nlohmann::json;
namespace fs = std::filesystem;

std::string Layout::relative(const std::string& path) const {
    return fs::relative(path, dir).string();
}
std::string Layout::absolute(const std::string& rel) const {
    return rel.empty() ? rel : (fs::path(dir) / rel).string();
}

double time_step(const campaign::Spec& spec) {
    return spec.scene.value("run", json::object()).value("dt", paper::dt);
}

double model_stress(double pressure_mpa) {
    return pressure_mpa * paper::mpa;
}

namespace {

// The perturbed runs of pressure index pi, forked from reference `ref`: every vibration time x
// (the amplitudes, 0 first: the control, then the twins of the control).
void add_perturbed_runs(const campaign::Spec& spec, size_t pi, const std::string& ref,
                        std::vector<db::RunRow>& rows) {
    const double p = spec.pressures_mpa[pi];
    const campaign::TimesRule& rule = spec.times[pi];
    const int n = rule.listed.empty() ? rule.count : static_cast<int>(rule.listed.size());
    for (int i = 0; i < n; ++i) {
        json times = rule.listed.empty()
                         ? json{{"pick", i}, {"count", rule.count}, {"after", rule.after}}
                         : json{{"listed", rule.listed[i]}};
        if (rule.online) times["online"] = true;  // only then: the default's ids stay
        const size_t n_runs = spec.amplitudes.size() + static_cast<size_t>(spec.twins);
        for (size_t k = 0; k < n_runs; ++k) {
            const bool twin = k >= spec.amplitudes.size();
            db::RunRow q;
            q.kind = "perturbed";
            q.pressure_mpa = p;
            q.parent = ref;
            q.vibration_index = i;
            q.amplitude = twin ? 0.0 : spec.amplitudes[k];
            json qp = {{"kind", q.kind},
                       {"parent", ref},
                       {"time", times},
                       {"amplitude", *q.amplitude},
                       {"extension", spec.extension},
                       {"vibration", spec.canonical.value("vibration", json::object())}};
            if (twin) {
                q.twin = static_cast<int>(k - spec.amplitudes.size()) + 1;
                qp["twin"] = *q.twin;
                qp["nudge"] = twin_nudge(spec, *q.twin);
            }
            if (spec.clock.covers(p, *q.amplitude, twin))
                qp["clock_advance"] = {{"margin", spec.clock.margin},
                                       {"horizon", spec.clock.horizon}};
            q.params_json = qp.dump();
            q.id = canonical_hash(qp) + canonical_hash(json{{"salt", qp}});
            rows.push_back(q);
        }
    }
}

}  // namespace

// One consolidation per pressure, serving one reference per speed (a study of several speeds is
// of references only, so a pressure with perturbed runs has one reference).
std::vector<db::RunRow> plan_runs(const campaign::Spec& spec) {
    std::vector<db::RunRow> rows;
    const json scene_hash = canonical_hash(spec.scene);
    for (size_t pi = 0; pi < spec.pressures_mpa.size(); ++pi) {
        const double p = spec.pressures_mpa[pi];
        db::RunRow c;
        c.kind = "consolidate";
        c.pressure_mpa = p;
        json cp = {{"kind", c.kind},
                   {"pressure_mpa", p},
                   {"scene", scene_hash},
                   {"consolidation", spec.canonical.value("consolidation", json::object())}};
        c.params_json = cp.dump();
        c.id = canonical_hash(cp) + canonical_hash(json{{"salt", cp}});
        rows.push_back(c);

        for (double v : shear_velocities(spec)) {
            db::RunRow r;
            r.kind = "reference";
            r.pressure_mpa = p;
            r.velocity = v;
            r.parent = c.id;
            json rp = {{"kind", r.kind},
                       {"parent", c.id},
                       {"shear", reference_shear_params(spec, shear_cell(spec, p, v))}};
            r.params_json = rp.dump();
            r.id = canonical_hash(rp) + canonical_hash(json{{"salt", rp}});
            rows.push_back(r);
            if (!spec.references_only) add_perturbed_runs(spec, pi, r.id, rows);
        }
    }
    return rows;
}

json consolidation_scene(const campaign::Spec& spec, double p) {
    json scene = spec.scene;
    const double sigma = model_stress(p);
    for (json& b : scene["boundary_sets"]) {
        const std::string name = b.value("name", "");
        if (name != "substrate_outer" && name != "driver_outer") continue;
        b.erase("x");
        b.erase("z");
        b["y"] = {{"servo",
                   {{"stress", sigma},
                    {"push", name == "substrate_outer" ? "+" : "-"},
                    {"gain", spec.consolidation.servo_gain},
                    {"max_speed", spec.consolidation.max_speed}}}};
    }
    scene["damping"] = spec.consolidation.damping;
    if (!spec.consolidation.materials.is_null()) scene["materials"] = spec.consolidation.materials;
    json& run = scene["run"];
    const double dt = time_step(spec);
    run.erase("until");
    run["steps"] = static_cast<std::int64_t>(spec.consolidation.max_time / dt);
    run["settle"] = {{"stress", sigma},
                     {"tolerance", spec.consolidation.tolerance},
                     {"kinetic_energy", spec.consolidation.kinetic_energy},
                     {"hold", spec.consolidation.hold}};
    // Only when set: the default leaves the run's parameters, and so its id, as they were.
    if (spec.consolidation.at_limit != "fail")
        run["settle"]["at_limit"] = spec.consolidation.at_limit;
    json& obs = scene["observe"];
    obs["stress_set"] = "driver_outer";
    obs["bottom_set"] = "substrate_outer";
    return scene;
}

json shear_patch(const campaign::Spec& spec, double p) {
    return shear_patch(spec, shear_cell(spec, p, spec.shear.velocity));
}

json shear_patch(const campaign::Spec& spec, const ShearCell& cell) {
    json patch = {{"damping", spec.shear.damping},
                  {"boundary_sets",
                   {{{"name", "substrate_outer"}},
                    {{"name", "driver_outer"},
                     {"x", {{"velocity", cell.velocity}, {"ramp_time", spec.shear.ramp_time}}},
                     {"y",
                      {{"servo",
                        {{"stress", model_stress(cell.pressure_mpa)},
                         {"push", "-"},
                         {"gain", cell.servo_gain},
                         {"max_speed", spec.shear.max_speed}}}}}}}}};
    if (!spec.shear.materials.is_null()) patch["materials"] = spec.shear.materials;
    return patch;
}

double window_begin(const campaign::Spec& spec, double t_prime) {
    return t_prime - 4 * spec.vibration.tau;
}
double window_end(const campaign::Spec& spec, double t_prime) {
    return t_prime + spec.vibration.duration + 4 * spec.vibration.tau;
}

double run_end(const campaign::Spec& spec, double t_prime) {
    return window_end(spec, t_prime) + spec.extension;
}

std::vector<double> fork_checkpoint_times(const campaign::Spec& spec, double shear_start) {
    return fork_checkpoint_times(spec, shear_start, spec.shear.duration);
}

std::vector<double> fork_checkpoint_times(const campaign::Spec& spec, double shear_start,
                                          double duration) {
    std::vector<double> out;
    const double every = spec.shear.fork_checkpoint_every;
    if (every <= 0) return out;
    for (long k = 1; k * every < duration; ++k) out.push_back(shear_start + k * every);
    return out;
}

double checkpoint_spacing(const campaign::Spec& spec) {
    return spec.shear.fork_checkpoint_every > 0 ? spec.shear.fork_checkpoint_every
                                                : spec.shear.checkpoint_every;
}

json twin_nudge(const campaign::Spec& spec, int twin) {
    return {{"particle", "loaded_gouge"}, {"dx", twin * spec.twin_nudge}};
}

json vibration_patch(const campaign::Spec& spec, double amplitude, double t_prime, int twin) {
    json patch = {{"boundary_sets",
                   {{{"name", "substrate_outer"},
                     {"y",
                      {{"vibration",
                        {{"amplitude", amplitude},
                         {"frequency", spec.vibration.frequency},
                         {"tau", spec.vibration.tau},
                         {"duration", spec.vibration.duration},
                         {"t_prime", t_prime}}}}}}}},
                  {"dense_windows", {{window_begin(spec, t_prime), run_end(spec, t_prime)}}}};
    if (twin > 0) patch["nudge"] = twin_nudge(spec, twin);
    return patch;
}

std::map<double, std::filesystem::path> reference_checkpoints(const campaign::Spec& spec,
                                                              const Layout& layout,
                                                              const std::string& reference) {
    namespace fs = std::filesystem;
    std::map<double, fs::path> out;
    const double dt = time_step(spec);
    if (!fs::exists(layout.run_dir(reference))) return out;
    for (const auto& e : fs::directory_iterator(layout.run_dir(reference))) {
        const std::string name = e.path().filename().string();
        if (name.rfind("cp_", 0) != 0 || e.path().extension() != ".h5") continue;
        out[std::stod(name.substr(3, 12)) * dt] = e.path();
    }
    return out;
}

}  // namespace gouge::plan
