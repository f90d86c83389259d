#include "io/scene_loader.hpp"

#include "core/errors.hpp"
#include "io/cost_guard.hpp"
#include "io/drive_reader.hpp"
#include "io/json_reader.hpp"
#include "io/material_reader.hpp"
#include "io/particle_file.hpp"
#include "neighbor/spatial_order.hpp"
#include "scene/paper_parameters.hpp"
#include "scene/sheared_layer.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gouge {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ConfigError(path + ": cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

int axis_of(const std::string& a) {
    return a == "x" ? 0 : a == "y" ? 1 : 2;
}

void read_generated(JsonReader& r, const json& g, const LoadOptions& options, Particles& p) {
    const std::string gp = "/particles/generate";
    if (!r.object(g, gp,
                  {"seed", "lx", "lz", "hcp_sheets", "roughness_thickness", "roughness_radii",
                   "gouge_thickness", "gouge_radii", "bond_tolerance", "max_failures"}))
        return;
    ShearedLayerSpec spec;
    spec.seed = static_cast<std::uint64_t>(r.integer(g, gp, "seed", 1, 0));
    spec.lx = r.number(g, gp, "lx", spec.lx, positive("L0"));
    spec.lz = r.number(g, gp, "lz", spec.lz, positive("L0"));
    spec.hcp_sheets = static_cast<int>(r.integer(g, gp, "hcp_sheets", 3, 1));
    spec.roughness_thickness =
        r.number(g, gp, "roughness_thickness", spec.roughness_thickness, non_negative("L0"));
    spec.gouge_thickness = r.number(g, gp, "gouge_thickness", spec.gouge_thickness, positive("L0"));
    spec.bond_tolerance = r.number(g, gp, "bond_tolerance", spec.bond_tolerance, in_range(0, 0.5));
    spec.max_failures = static_cast<int>(r.integer(g, gp, "max_failures", 3000, 10));
    auto range = [&](const char* key, double& lo, double& hi) {
        if (!g.contains(key)) return;
        const json& v = g.at(key);
        if (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number() &&
            v[0].get<double>() > 0 && v[0].get<double>() <= v[1].get<double>()) {
            lo = v[0];
            hi = v[1];
        } else {
            r.error(gp + "/" + key, v, "must be [rmin, rmax] with 0 < rmin <= rmax (L0)");
        }
    };
    range("roughness_radii", spec.roughness_rmin, spec.roughness_rmax);
    range("gouge_radii", spec.gouge_rmin, spec.gouge_rmax);
    if (!r.ok()) return;
    try {
        check_memory(estimated_particle_count(spec), "generate", options.force);
        p = generate_sheared_layer(spec, nullptr);
    } catch (const ConfigError& e) {
        r.error(gp, e.what());
    }
}

// Rows [id, x, y, z, radius, group] or [..., vx, vy, vz, wx, wy, wz]; group as code.
void read_inline(JsonReader& r, const json& rows, Particles& p) {
    if (!rows.is_array() || rows.empty()) {
        r.error("/particles/inline", rows, "must be a non-empty list of particle rows");
        return;
    }
    p.resize(static_cast<Index>(rows.size()));
    for (size_t k = 0; k < rows.size(); ++k) {
        const json& row = rows[k];
        const std::string rp = "/particles/inline/" + std::to_string(k);
        const bool shape = row.is_array() && (row.size() == 6 || row.size() == 12);
        // id and group code integers (a float beyond int range is not converted: found by
        // fuzzing), the rest numbers.
        bool numbers = shape && row[0].is_number_integer() && row[5].is_number_integer();
        for (size_t c = 0; numbers && c < row.size(); ++c) numbers = numbers && row[c].is_number();
        const std::int64_t code = numbers ? row[5].get<std::int64_t>() : -1;
        const auto g =
            code >= 0 && code <= 4 ? group_from_code(static_cast<int>(code)) : std::nullopt;
        if (!numbers || !g || !(row[4].get<double>() > 0)) {
            r.error(rp, row,
                    "must be [id, x, y, z, radius > 0, group code 0..4] (+ vx vy vz wx wy wz)");
            continue;
        }
        const Index i = static_cast<Index>(k);
        p.id[i] = row[0].get<Id>();
        p.x.col(i) = Vec3(row[1], row[2], row[3]);
        p.radius[i] = row[4];
        p.group[i] = *g;
        if (row.size() == 12) {
            p.v.col(i) = Vec3(row[6], row[7], row[8]);
            p.w.col(i) = Vec3(row[9], row[10], row[11]);
        }
    }
}

void read_particles(JsonReader& r, const json& doc, const std::string& folder,
                    const LoadOptions& options, Particles& p) {
    const json& src = doc.contains("particles") ? doc.at("particles") : json();
    if (!r.object(src, "/particles", {"file", "inline", "generate"})) return;
    if (src.contains("generate")) {
        read_generated(r, src.at("generate"), options, p);
        return;
    }
    if (src.contains("inline")) {
        read_inline(r, src.at("inline"), p);
        if (src.contains("file")) r.error("/particles", "give either file or inline, not both");
        return;
    }
    const std::string file = r.string(src, "/particles", "file", std::nullopt);
    if (file.empty()) return;
    fs::path fp(file);
    if (fp.is_relative()) fp = fs::path(folder) / fp;
    read_particle_file(fp.string(), p);
}

void read_mass(JsonReader& r, const json& doc, Particles& p) {
    const double density = r.number(doc, "", "density", 1.0, positive("M0/L0^3"));
    if (r.string(doc, "", "mass", "density", {"density", "r3"}) == "r3")
        set_mass_r_cubed(p, density);
    else
        set_mass_from_density(p, density);
    // A model without the gouge's spin (the fidelity ladder's rung): torques are still summed,
    // but no gouge sphere turns (blocks never do); a spin given in the particle file is dropped.
    if (!r.boolean(doc, "", "gouge_rotation", true))
        for (Index i = 0; i < p.size(); ++i)
            if (p.group[i].kind == Kind::gouge) {
                p.inv_inertia[i] = 0.0;
                p.w.col(i).setZero();
            }
}

void read_box(JsonReader& r, const json& doc, Box& box) {
    const json b = doc.value("box", json::object());
    if (!r.object(b, "/box", {"periodic_x", "lx"})) return;
    box.periodic_x = r.boolean(b, "/box", "periodic_x", false);
    box.lx = r.number(b, "/box", "lx", box.periodic_x ? std::nullopt : std::optional<double>(0.0),
                      non_negative("L0"));
}

// The walls.
void read_walls(JsonReader& r, const json& doc, ForceField& ff) {
    if (!doc.contains("walls")) return;
    const json& walls = doc.at("walls");
    if (!walls.is_array()) r.error("/walls", walls, "must be an array of walls");
    for (size_t k = 0; walls.is_array() && k < walls.size(); ++k) {
        const std::string wp = "/walls/" + std::to_string(k);
        const json& w = walls[k];
        if (!r.object(w, wp, {"axis", "position", "side", "stiffness"})) continue;
        ElasticWall ew;
        ew.axis = static_cast<std::uint8_t>(
            axis_of(r.string(w, wp, "axis", std::nullopt, {"x", "y", "z"})));
        ew.position = r.number(w, wp, "position", std::nullopt);
        ew.side = r.string(w, wp, "side", std::nullopt, {"+", "-"}) == "+" ? 1.0 : -1.0;
        ew.k = r.number(w, wp, "stiffness", std::nullopt, positive("M0/t0^2"));
        ff.walls.push_back(ew);
    }
}

void read_contact_damping(JsonReader& r, const json& doc, ForceField& ff) {
    ff.scaling = r.string(doc, "", "stiffness_scaling", "none", {"none", "radius"}) == "radius"
                     ? StiffnessScaling::radius
                     : StiffnessScaling::none;
    ff.damping = r.number(doc, "", "damping", 0.0, non_negative("1/t0"));
    ff.local_damping = r.number(doc, "", "local_damping", 0.0, in_range(0.0, 0.99));
}

// Materials: every pair of kinds present in the scene needs one.
void read_scene_materials(JsonReader& r, const json& doc, const Particles& p, ForceField& ff) {
    std::set<int> kinds;
    for (const Group& g : p.group) kinds.insert(static_cast<int>(g.kind));
    std::set<int> have = read_materials(r, doc.value("materials", json::array()), "/materials", ff);
    for (int a : kinds)
        for (int b : kinds)
            if (a <= b && !have.count(material_row(static_cast<Kind>(a), static_cast<Kind>(b))))
                r.error("/materials", std::string("no material between \"") +
                                          kind_name(static_cast<Kind>(a)) + "\" and \"" +
                                          kind_name(static_cast<Kind>(b)) +
                                          "\" (both occur in the scene)");
}

void read_bonds(JsonReader& r, const json& doc, Simulation& sim) {
    if (!doc.contains("bonds")) return;
    const json& b = doc.at("bonds");
    if (!r.object(b, "/bonds", {"tolerance", "stiffness"})) return;
    const double tol =
        r.number(b, "/bonds", "tolerance", std::nullopt, in_range(0.0, 0.5, "fraction of ri + rj"));
    const double kr = r.number(b, "/bonds", "stiffness", std::nullopt, positive("M0/t0^2"));
    if (r.ok()) sim.bonds = make_bonds(sim.p, sim.box, tol, kr);
}

std::optional<SettleRule> read_settle(JsonReader& r, const json& st) {
    const std::string sp = "/run/settle";
    if (!r.object(st, sp, {"stress", "tolerance", "kinetic_energy", "hold", "at_limit"}))
        return std::nullopt;
    SettleRule rule;
    rule.stress = r.number(st, sp, "stress", std::nullopt, positive("M0/(L0 t0^2)"));
    rule.tolerance = r.number(st, sp, "tolerance", 0.01, in_range(1e-6, 0.5));
    rule.kinetic_energy =
        r.number(st, sp, "kinetic_energy", 1e-7, positive("M0 L0^2/t0^2 per gouge particle"));
    rule.hold = r.number(st, sp, "hold", 0.05, non_negative("t0"));
    rule.accept_stress_at_limit =
        r.string(st, sp, "at_limit", "fail", {"fail", "accept_stress"}) == "accept_stress";
    return rule;
}

// /run/steps, or /run/until in steps of dt.
std::int64_t read_steps(JsonReader& r, const json& run, double dt) {
    if (run.contains("steps") && run.contains("until"))
        r.error("/run", "give either steps or until, not both");
    if (!run.contains("until")) return r.integer(run, "/run", "steps", 0, 0);
    const double until = r.number(run, "/run", "until", std::nullopt, positive("t0"));
    if (until / dt < 4e18) return static_cast<std::int64_t>(std::llround(until / dt));
    std::ostringstream text;
    text << dt;
    r.error("/run/until", run.value("until", json()),
            "with /run/dt = " + text.str() + " gives more than 4e18 steps");
    return 0;
}

// Run control.
void read_run(JsonReader& r, const json& doc, Simulation& sim, LoadedScene& out) {
    const json run = doc.value("run", json::object());
    if (!r.object(run, "/run",
                  {"dt", "integrator", "steps", "until", "sample_every", "skin", "dt_safety",
                   "dense_windows", "settle"}))
        return;
    if (run.contains("settle")) {
        if (auto rule = read_settle(r, run.at("settle"))) out.settle = rule;
    }
    sim.dt = r.number(run, "/run", "dt", paper::dt, positive("t0"));
    const std::string integ = r.string(run, "/run", "integrator", "symplectic_euler",
                                       {"symplectic_euler", "velocity_verlet"});
    if (auto i = integrator_from_name(integ)) sim.integrator = *i;
    sim.sample_every = r.integer(run, "/run", "sample_every", 100, 1);
    sim.skin = r.number(run, "/run", "skin", 0.1, positive("L0"));
    out.dt_safety = r.number(run, "/run", "dt_safety", default_dt_safety, in_range(1e-3, 2.0));
    out.steps = read_steps(r, run, sim.dt);
    if (run.contains("dense_windows"))
        sim.dense_windows = read_windows(r, run.at("dense_windows"), "/run/dense_windows");
}

// The /observe section: the stress area, and the names of the sets it observes.
struct ObservedSets {
    std::string stress_set, bottom_set;
};

ObservedSets read_observe(JsonReader& r, const json& obs, double area, Simulation& sim) {
    ObservedSets names;
    if (r.object(obs, "/observe", {"stress_set", "bottom_set", "area"})) {
        area = r.number(obs, "/observe", "area", area, positive("L0^2"));
        names.stress_set = r.string(obs, "/observe", "stress_set", "");
        names.bottom_set = r.string(obs, "/observe", "bottom_set", "");
    }
    sim.observe.area = area;
    return names;
}

// The particles a /boundary_sets/k/select picks: by group, Y range and id, then optionally the
// outermost sheet; `taken` marks the particles of the sets before.
void select_members(JsonReader& r, const json& sel, const std::string& selp, const Particles& p,
                    std::vector<bool>& taken, BoundarySet& bs) {
    std::set<int> codes;
    bool by_group = sel.contains("groups");
    for (const json& g : sel.value("groups", json::array())) {
        const auto grp =
            g.is_string() ? group_from_name(g.get<std::string>()) : std::optional<Group>();
        if (!grp)
            r.error(selp + "/groups", g,
                    "must name groups: gouge, substrate_hcp, substrate_roughness, "
                    "driver_hcp, driver_roughness");
        else
            codes.insert(group_code(*grp));
    }
    const double ymin = r.number(sel, selp, "y_min", -HUGE_VAL);
    const double ymax = r.number(sel, selp, "y_max", HUGE_VAL);
    std::set<Id> ids;
    const bool by_id = sel.contains("ids");
    for (const json& id : sel.value("ids", json::array())) {
        if (id.is_number_integer())
            ids.insert(id.get<Id>());
        else
            r.error(selp + "/ids", id, "must be particle ids (integers)");
    }
    // "outermost": "bottom" | "top" keeps, of the particles selected otherwise, those
    // within 1e-3 of the lowest (highest) Y among them: the outer sheet of a block.
    const std::string outer = r.string(sel, selp, "outermost", "", {"", "bottom", "top"});
    auto chosen = [&](Index i) {
        return (!by_group || codes.count(group_code(p.group[i]))) && p.x(1, i) >= ymin &&
               p.x(1, i) <= ymax && (!by_id || ids.count(p.id[i]));
    };
    double extreme = outer == "top" ? -HUGE_VAL : HUGE_VAL;
    for (Index i = 0; i < p.size(); ++i) {
        if (!chosen(i)) continue;
        extreme = outer == "top" ? std::max(extreme, p.x(1, i)) : std::min(extreme, p.x(1, i));
    }
    for (Index i = 0; i < p.size(); ++i) {
        if (!chosen(i)) continue;
        if (!outer.empty() && std::abs(p.x(1, i) - extreme) > 1e-3) continue;
        if (taken[i]) {
            r.error(selp, "particle id " + std::to_string(p.id[i]) +
                              " is already in another boundary set");
            break;
        }
        taken[i] = true;
        bs.members.push_back(i);
    }
    if (bs.members.empty() && r.ok()) r.error(selp, sel, "selects no particle");
}

void read_boundary_sets(JsonReader& r, const json& doc, Simulation& sim) {
    const json sets = doc.value("boundary_sets", json::array());
    if (!sets.is_array()) r.error("/boundary_sets", sets, "must be an array");
    std::vector<bool> taken(sim.p.size(), false);
    for (size_t k = 0; sets.is_array() && k < sets.size(); ++k) {
        const std::string sp = "/boundary_sets/" + std::to_string(k);
        const json& s = sets[k];
        if (!r.object(s, sp, {"name", "select", "x", "y", "z", "internal_forces", "tether"}))
            continue;
        BoundarySet bs;
        bs.name = r.string(s, sp, "name", std::nullopt);
        bs.internal_forces = r.boolean(s, sp, "internal_forces", true);
        bs.tether = read_tether(r, s, sp, bs.internal_forces);
        if (sim.set_index(bs.name) >= 0)
            r.error(sp + "/name", s.value("name", json()), "must be unique");
        const json sel = s.value("select", json::object());
        const std::string selp = sp + "/select";
        if (r.object(sel, selp, {"groups", "y_min", "y_max", "ids", "outermost"}))
            select_members(r, sel, selp, sim.p, taken, bs);
        for (int a = 0; a < 3; ++a)
            read_motion(r, s, sp, a, bs.axis[a], sim.observe.area, 0.0, bs.tethered());
        sim.sets.push_back(std::move(bs));
    }
}

// The index of the boundary set that /observe/`key` names.
int observed_set(JsonReader& r, const json& obs, const std::string& key, const std::string& name,
                 const Simulation& sim) {
    const int index = sim.set_index(name);
    if (index < 0) r.error("/observe/" + key, obs.value(key, json()), "must name a boundary set");
    return index;
}

}  // namespace

LoadedScene load_scene(const std::string& path, const LoadOptions& options) {
    JsonReader r(path);
    const json doc = r.parse(read_text(path));
    r.finish();
    return load_scene(doc, path, fs::path(path).parent_path().string(), options);
}

LoadedScene load_scene(const json& doc, const std::string& origin, const std::string& folder,
                       const LoadOptions& options) {
    JsonReader r(origin);
    LoadedScene out;
    out.scene = doc;
    Simulation& sim = out.sim;
    if (!r.object(doc, "",
                  {"particles", "density", "mass", "gouge_rotation", "box", "walls",
                   "stiffness_scaling", "materials", "bonds", "damping", "local_damping",
                   "boundary_sets", "observe", "run", "description"}))
        r.finish();

    read_particles(r, doc, folder, options, sim.p);
    r.finish();  // nothing below makes sense without particles
    Particles& p = sim.p;
    read_mass(r, doc, p);
    read_box(r, doc, sim.box);
    read_walls(r, doc, sim.ff);
    read_contact_damping(r, doc, sim.ff);
    read_scene_materials(r, doc, p, sim.ff);
    // Memory order follows space (before bonds and boundary sets refer to indices).
    if (p.size() > 0) sort_spatially(p, sim.box, 2.0 * p.radius.maxCoeff());
    read_bonds(r, doc, sim);
    read_run(r, doc, sim, out);
    // Observables need the stress area before the servos read their stress.
    const json obs = doc.value("observe", json::object());
    const ObservedSets observed = read_observe(r, obs, scene_stress_area(doc).value_or(1.0), sim);
    read_boundary_sets(r, doc, sim);
    if (out.settle && observed.stress_set.empty())
        r.error("/run/settle", "needs /observe/stress_set to measure the normal stress");
    if (!observed.stress_set.empty())
        sim.observe.stress_set = observed_set(r, obs, "stress_set", observed.stress_set, sim);
    if (!observed.bottom_set.empty())
        sim.observe.bottom_set = observed_set(r, obs, "bottom_set", observed.bottom_set, sim);
    r.finish();
    for (BoundarySet& bs : sim.sets) attach(bs, p);
    return out;
}

std::string check_time_step(const Simulation& sim, double dt_safety, const std::string& origin) {
    const StabilityEstimate est = sim.stability();
    if (std::isfinite(est.critical_dt) && sim.dt < min_dt_fraction * est.critical_dt) {
        std::ostringstream msg;
        msg << origin << ": /run/dt = " << sim.dt << ": below " << min_dt_fraction
            << " x the critical step " << est.critical_dt
            << " (nothing would move in any run of sane length); pass --force to run anyway";
        throw ConfigError(msg.str());
    }
    if (!(sim.dt > dt_safety * est.critical_dt)) {
        if (!(sim.dt > est.estimate_dt)) return "";
        std::ostringstream warn;
        warn << "[warn] " << origin << ": /run/dt = " << sim.dt << " is above " << est.estimate_dt
             << ", the bound 2/omega for particle id " << est.estimate_particle << " held by "
             << est.coordination << " springs" << (est.rotates ? " and spinning" : "")
             << " (within the guard's " << dt_safety
             << " x sqrt(m/k) = " << dt_safety * est.critical_dt
             << "; docs/results/fidelity.md, Stability: where runs really fail); watch the energy";
        return warn.str();
    }
    std::ostringstream msg;
    msg << origin << ": /run/dt = " << sim.dt << ": must be <= " << dt_safety * est.critical_dt
        << " (dt_safety " << dt_safety << " x critical step " << est.critical_dt
        << " = sqrt(m/k) of particle id " << est.particle << ", m = " << est.mass
        << ", k = " << est.stiffness << "); pass --force to run anyway";
    throw ConfigError(msg.str());
}

std::optional<double> scene_stress_area(const json& scene) {
    if (!scene.is_object()) return std::nullopt;
    const json observe = scene.value("observe", json::object());
    if (observe.is_object() && observe.value("area", json()).is_number())
        return observe.at("area").get<double>();
    const json box = scene.value("box", json::object());
    const json walls = scene.value("walls", json::array());
    if (!box.is_object() || !box.value("lx", json()).is_number() || !walls.is_array())
        return std::nullopt;
    std::vector<double> zs;
    for (const json& w : walls)
        if (w.is_object() && w.value("axis", json()) == "z" &&
            w.value("position", json()).is_number())
            zs.push_back(w.at("position").get<double>());
    const double area = zs.size() == 2 ? box.at("lx").get<double>() * std::abs(zs[1] - zs[0]) : 0.0;
    return area > 0 ? std::optional<double>(area) : std::nullopt;
}

}  // namespace gouge
