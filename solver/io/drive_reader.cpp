#include "io/drive_reader.hpp"

#include "core/errors.hpp"
#include "io/material_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace gouge {

using nlohmann::json;

void read_motion(JsonReader& r, const json& set, const std::string& path, int axis, AxisMotion& m,
                 double area, double now, bool tethered) {
    const std::string ax = axis == 0 ? "x" : axis == 1 ? "y" : "z";
    if (!set.contains(ax)) return;
    const json& a = set.at(ax);
    const std::string p = path + "/" + ax;
    if (a.is_string()) {
        if (a.get<std::string>() != "fixed") r.error(p, a, "must be \"fixed\" or an object");
        return;
    }
    if (!r.object(a, p,
                  {"velocity", "initial_velocity", "ramp_time", "start", "vibration", "servo"}))
        return;
    if (a.contains("velocity")) {
        VelocityRamp v;
        v.v0 = r.number(a, p, "velocity", std::nullopt);
        v.v_initial = r.number(a, p, "initial_velocity", 0.0);
        v.ramp_time = r.number(a, p, "ramp_time", 0.0, non_negative("t0"));
        v.t_start = r.number(a, p, "start", now);
        m.ramp = v;
    } else if (a.contains("initial_velocity")) {
        r.error(p + "/initial_velocity", a.at("initial_velocity"),
                "needs \"velocity\": the speed the ramp goes to");
    }
    if (a.contains("vibration")) {
        const json& v = a.at("vibration");
        const std::string vp = p + "/vibration";
        if (r.object(v, vp, {"amplitude", "frequency", "tau", "duration", "t_prime"})) {
            Vibration vib;
            vib.amplitude = r.number(v, vp, "amplitude", std::nullopt, non_negative("L0"));
            vib.frequency = r.number(v, vp, "frequency", 1000.0, positive("1/t0"));
            vib.tau = r.number(v, vp, "tau", 0.01, positive("t0"));
            vib.duration = r.number(v, vp, "duration", 0.02, non_negative("t0"));
            vib.t_prime = r.number(v, vp, "t_prime", std::nullopt);
            m.vibration = vib;
        }
    }
    if (a.contains("servo")) {
        const json& s = a.at("servo");
        const std::string sp = p + "/servo";
        for (const char* key : {"gain", "max_speed"})
            if (tethered && s.is_object() && s.contains(key))
                r.error(sp + "/" + key, s.at(key),
                        "not for a tethered set: its servo places the anchors where the springs "
                        "carry the load, every step");
        if (r.object(s, sp, {"stress", "push", "gain", "max_speed"})) {
            Servo sv;
            sv.load = r.number(s, sp, "stress", std::nullopt, non_negative("M0/(L0 t0^2)")) * area;
            sv.push = r.string(s, sp, "push", std::nullopt, {"+", "-"}) == "+" ? 1.0 : -1.0;
            if (!tethered) {
                sv.gain = r.number(s, sp, "gain", std::nullopt, positive("L0/(t0 force)"));
                sv.max_speed = r.number(s, sp, "max_speed", 0.1, positive("L0/t0"));
            }
            m.servo = sv;
        }
    }
}

double read_tether(JsonReader& r, const json& set, const std::string& path, bool internal_forces) {
    if (!set.contains("tether")) return 0.0;
    if (!internal_forces)
        r.error(path + "/tether", set.at("tether"),
                "a tethered set's members move apart: it cannot be one rigid body "
                "(internal_forces false)");
    return r.number(set, path, "tether", std::nullopt, positive("force/L0"));
}

namespace {

// The "nudge" of a patch: which particle (array index) moves by how much; -1 when there is none.
struct Nudge {
    Index particle = -1;
    Vec3 dx = Vec3::Zero();
};

Nudge read_nudge(JsonReader& r, const Simulation& sim, const json& patch) {
    Nudge n;
    if (!patch.contains("nudge")) return n;
    const json& o = patch.at("nudge");
    if (!r.object(o, "/nudge", {"particle", "dx", "dy", "dz"})) return n;
    const json who = o.value("particle", json());
    auto free_gouge = [&](Index i) {
        return sim.p.group[i].kind == Kind::gouge && sim.p.inv_mass[i] > 0;
    };
    if (who == "first_gouge") {
        for (Index i = 0; i < sim.p.size(); ++i)
            if (free_gouge(i) && (n.particle < 0 || sim.p.id[i] < sim.p.id[n.particle]))
                n.particle = i;
        if (n.particle < 0) r.error("/nudge/particle", who, "the run has no free gouge particle");
    } else if (who == "loaded_gouge") {
        // The largest force of the last evaluation: a particle in contact, whose nudge reaches
        // its neighbours at the next step (a rattler's would wait for its next collision).
        double most = 0;
        for (Index i = 0; i < sim.p.size(); ++i) {
            const double f = sim.p.f.col(i).squaredNorm();
            if (free_gouge(i) &&
                (f > most || (f == most && f > 0 && sim.p.id[i] < sim.p.id[n.particle])))
                most = f, n.particle = i;
        }
        if (n.particle < 0)
            r.error("/nudge/particle", who, "no free gouge particle carries a force");
    } else if (who.is_number_integer()) {
        const auto it = std::find(sim.p.id.begin(), sim.p.id.end(), who.get<Id>());
        if (it == sim.p.id.end() || sim.p.inv_mass[it - sim.p.id.begin()] == 0)
            r.error("/nudge/particle", who, "must be the id of a free (not prescribed) particle");
        else
            n.particle = static_cast<Index>(it - sim.p.id.begin());
    } else {
        r.error("/nudge/particle", who,
                "must be a particle id, \"first_gouge\" or \"loaded_gouge\"");
    }
    const char* keys[3] = {"dx", "dy", "dz"};
    for (int a = 0; a < 3; ++a)
        n.dx[a] = r.number(o, "/nudge", keys[a], 0.0, in_range(-1e-3, 1e-3, "L0"));
    if (n.dx.isZero(0.0)) r.error("/nudge", o, "must move the particle (dx, dy or dz != 0)");
    return n;
}

}  // namespace

void apply_drive_patch(Simulation& sim, const json& patch, const std::string& origin) {
    JsonReader r(origin);
    if (!r.object(patch, "",
                  {"boundary_sets", "dense_windows", "damping", "local_damping", "materials",
                   "nudge", "description"}))
        r.finish();
    const Nudge nudge = read_nudge(r, sim, patch);
    ForceField ff = sim.ff;
    if (patch.contains("materials")) read_materials(r, patch.at("materials"), "/materials", ff);
    const double damping = r.number(patch, "", "damping", sim.ff.damping, non_negative("1/t0"));
    const double local_damping =
        r.number(patch, "", "local_damping", sim.ff.local_damping, in_range(0.0, 0.99));
    const json sets = patch.value("boundary_sets", json::array());
    if (!sets.is_array()) r.error("/boundary_sets", sets, "must be an array");
    std::vector<std::pair<int, BoundarySet>> replaced;
    for (size_t k = 0; sets.is_array() && k < sets.size(); ++k) {
        const std::string sp = "/boundary_sets/" + std::to_string(k);
        const json& s = sets[k];
        if (!r.object(s, sp, {"name", "tether", "x", "y", "z"})) continue;
        if (!s.contains("name")) {
            r.error(sp, "needs a \"name\": the boundary set to drive");
            continue;
        }
        const std::string name = r.string(s, sp, "name", std::nullopt);
        const int index = sim.set_index(name);
        if (index < 0) {
            std::string names;
            for (const auto& b : sim.sets) names += (names.empty() ? "" : ", ") + b.name;
            r.error(sp + "/name", s.value("name", json()),
                    "must name a boundary set of the run (" + names + ")");
            continue;
        }
        BoundarySet b = sim.sets[index];
        if (const double stiffness = read_tether(r, s, sp, b.internal_forces); stiffness > 0.0)
            b.tether = stiffness;
        for (int a = 0; a < 3; ++a) {
            b.axis[a] = AxisMotion{};
            read_motion(r, s, sp, a, b.axis[a], sim.observe.area, sim.time(), b.tethered());
        }
        replaced.emplace_back(index, std::move(b));
    }
    std::vector<std::pair<double, double>> windows;
    if (patch.contains("dense_windows"))
        windows = read_windows(r, patch.at("dense_windows"), "/dense_windows");
    r.finish();
    for (auto& [index, b] : replaced) {
        rebase(sim.sets[index], sim.p, sim.time());
        const Mat3X x0 = sim.sets[index].x0;
        const bool tethered_now = b.tethered() && !sim.sets[index].tethered();
        sim.sets[index] = std::move(b);
        sim.sets[index].x0 = x0;
        sim.sets[index].anchor_offset.setZero();
        if (tethered_now) attach(sim.sets[index], sim.p);  // free the members: x0 = positions
    }
    for (const auto& w : windows) sim.dense_windows.push_back(w);
    if (nudge.particle >= 0) sim.p.x.col(nudge.particle) += nudge.dx;
    sim.ff = ff;
    sim.ff.damping = damping;
    sim.ff.local_damping = local_damping;
}

std::vector<std::pair<double, double>> read_windows(JsonReader& r, const json& dw,
                                                    const std::string& path) {
    std::vector<std::pair<double, double>> windows;
    bool good = dw.is_array();
    for (size_t k = 0; good && k < dw.size(); ++k) {
        good = dw[k].is_array() && dw[k].size() == 2 && dw[k][0].is_number() &&
               dw[k][1].is_number() && dw[k][0].get<double>() <= dw[k][1].get<double>();
        if (good) windows.emplace_back(dw[k][0], dw[k][1]);
    }
    if (!good) r.error(path, dw, "must be a list of [begin, end] times (t0)");
    return windows;
}

json read_json_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw ConfigError(path + ": cannot open");
    std::stringstream ss;
    ss << in.rdbuf();
    JsonReader r(path);
    json doc = r.parse(ss.str());
    r.finish();
    return doc;
}

}  // namespace gouge
