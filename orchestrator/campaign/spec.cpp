#include "campaign/spec.hpp"

#include "core/errors.hpp"
#include "io/drive_reader.hpp"
#include "io/json_reader.hpp"

#include <algorithm>
#include <filesystem>

namespace gouge::campaign {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int max_base_depth = 8;

// A scene file with its particle file made absolute, so that the scene stands on its own.
json read_scene_file(const fs::path& path) {
    json scene = read_json_file(path.string());
    if (scene.is_object() && scene.contains("particles") && scene["particles"].is_object() &&
        scene["particles"].contains("file") && scene["particles"]["file"].is_string()) {
        fs::path pf(scene["particles"]["file"].get<std::string>());
        if (pf.is_relative()) pf = path.parent_path() / pf;
        scene["particles"]["file"] = fs::absolute(pf).string();
    }
    return scene;
}

// A campaign document and the folder its scene is resolved against.
struct Document {
    json doc;
    std::string folder;
};

// The scene file at `where`'s /scene (relative to `folder`), or a ConfigError naming it.
fs::path existing_scene_file(const json& name, const fs::path& folder, const std::string& where,
                             const std::string& pointer) {
    fs::path sp(name.get<std::string>());
    if (sp.is_relative()) sp = folder / sp;
    std::error_code ec;
    if (!fs::exists(sp, ec))
        throw ConfigError(where + ": " + pointer + " = " + name.dump() +
                          ": must name an existing scene file (" + sp.string() + ")");
    return sp;
}

// A scene written as {"base": FILE, ...}: the scene FILE (relative to the campaign file) with the
// other keys merged in as a JSON merge patch, so that a campaign states its changes to a shared
// scene (e.g. a protocol's two keys) instead of copying it. Inlined here; the document's folder
// becomes the scene file's. False when the scene has no base.
bool inline_scene_base(Document& d, const std::string& origin) {
    if (!d.doc.is_object() || !d.doc.contains("scene") || !d.doc["scene"].is_object() ||
        !d.doc["scene"].contains("base"))
        return false;
    json patch = d.doc["scene"];
    const json name = patch.at("base");
    if (!name.is_string() || name.get<std::string>().empty())
        throw ConfigError(origin + ": /scene/base = " + name.dump() +
                          ": must name a scene file (relative to the campaign file)");
    const fs::path sp = existing_scene_file(name, d.folder, origin, "/scene/base");
    patch.erase("base");
    json scene = read_scene_file(sp);
    scene.merge_patch(patch);
    d.doc["scene"] = scene;
    d.folder = sp.parent_path().string();
    return true;
}

// The campaign file at `path`, its base resolved. {"base": FILE, ...} is the campaign FILE
// (relative to this one) with the other keys merged in as a JSON merge patch (RFC 7386: objects
// merge key by key, anything else replaces, null removes). The base's scene is inlined first, so
// that a variant can change one scene key; a scene the variant names by file replaces it.
Document load_campaign(const std::string& path, int depth) {
    std::error_code ec;  // a name the system cannot even look up (too long) is missing too
    if (!fs::exists(path, ec)) throw ConfigError(path + ": no such campaign file");
    Document d{read_json_file(path), fs::path(path).parent_path().string()};
    const bool own_scene_base = inline_scene_base(d, path);
    if (!d.doc.is_object() || !d.doc.contains("base")) return d;

    json& doc = d.doc;
    const fs::path folder = fs::path(path).parent_path();
    const json base = doc.at("base");
    const std::string where = path + ": /base = " + base.dump() + ": ";
    if (!base.is_string() || base.get<std::string>().empty())
        throw ConfigError(where + "must name a campaign file (relative to this one)");
    fs::path base_path(base.get<std::string>());
    if (base_path.is_relative()) base_path = folder / base_path;
    if (!fs::exists(base_path, ec))
        throw ConfigError(where + "must name an existing campaign file (" + base_path.string() +
                          ")");
    if (depth >= max_base_depth)
        throw ConfigError(where + "bases nest deeper than " + std::to_string(max_base_depth) +
                          " (does a file name itself?)");
    Document b = load_campaign(base_path.string(), depth + 1);
    if (b.doc.is_object() && b.doc.contains("scene") && b.doc["scene"].is_string()) {
        const fs::path sp =
            existing_scene_file(b.doc["scene"], b.folder, base_path.string(), "/scene");
        b.doc["scene"] = read_scene_file(sp);
        b.folder = sp.parent_path().string();
    }
    doc.erase("base");
    if (doc.contains("scene") && doc["scene"].is_string()) {
        fs::path sp(doc["scene"].get<std::string>());
        if (sp.is_relative()) doc["scene"] = (folder / sp).string();
    }
    if (own_scene_base) {  // a scene built on a file replaces the base's, as a file would
        b.doc.erase("scene");
        b.folder = d.folder;
    }
    b.doc.merge_patch(doc);
    return b;
}

// The scene: a file (relative to the campaign file) or the scene document itself (as in the
// campaign folder's own copy, which is self-contained).
void read_scene(JsonReader& r, const json& doc, const std::string& folder, Spec& s) {
    if (doc.contains("scene") && doc.at("scene").is_object()) {
        s.scene = doc.at("scene");
        s.scene_folder = folder;
        return;
    }
    const std::string scene = r.string(doc, "", "scene", std::nullopt);
    if (scene.empty()) return;
    fs::path sp(scene);
    if (sp.is_relative()) sp = fs::path(folder) / sp;
    std::error_code ec;
    if (!fs::exists(sp, ec)) {
        r.error("/scene", doc.value("scene", json()),
                "must name an existing scene file (" + sp.string() + ")");
        return;
    }
    try {
        s.scene = read_scene_file(sp);
        s.scene_folder = sp.parent_path().string();
    } catch (const ConfigError& e) {
        r.error("/scene", e.what());
    }
}

void read_pressures(JsonReader& r, const json& doc, Spec& s) {
    const json pressures = doc.value("pressures_MPa", json());
    if (!pressures.is_array() || pressures.empty())
        r.error("/pressures_MPa", pressures, "must be a non-empty list of pressures > 0 (MPa)");
    for (size_t k = 0; pressures.is_array() && k < pressures.size(); ++k) {
        const json& p = pressures[k];
        if (!p.is_number() || p.get<double>() <= 0)
            r.error("/pressures_MPa/" + std::to_string(k), p, "must be > 0 (MPa)");
        else
            s.pressures_mpa.push_back(p.get<double>());
    }
}

void read_consolidation(JsonReader& r, const json& doc, Consolidation& x) {
    const json c = doc.value("consolidation", json::object());
    if (!r.object(c, "/consolidation",
                  {"servo_gain", "max_speed", "damping", "max_time", "tolerance", "kinetic_energy",
                   "hold", "at_limit", "materials"}))
        return;
    x.servo_gain = r.number(c, "/consolidation", "servo_gain", x.servo_gain, positive());
    x.max_speed = r.number(c, "/consolidation", "max_speed", x.max_speed, positive("L0/t0"));
    x.damping = r.number(c, "/consolidation", "damping", x.damping, non_negative("1/t0"));
    x.max_time = r.number(c, "/consolidation", "max_time", x.max_time, positive("t0"));
    x.tolerance = r.number(c, "/consolidation", "tolerance", x.tolerance, in_range(1e-6, 0.5));
    x.kinetic_energy =
        r.number(c, "/consolidation", "kinetic_energy", x.kinetic_energy, positive());
    x.hold = r.number(c, "/consolidation", "hold", x.hold, non_negative("t0"));
    x.at_limit = r.string(c, "/consolidation", "at_limit", x.at_limit, {"fail", "accept_stress"});
    if (c.contains("materials")) x.materials = c.at("materials");
}

// shear.velocities: several speeds, each > 0, kept ascending and distinct; `velocity` is the
// first (an alternative to `velocity`).
void read_velocities(JsonReader& r, const json& sh, Shear& x) {
    if (!sh.contains("velocities")) return;
    const json& v = sh.at("velocities");
    if (sh.contains("velocity"))
        r.error("/shear/velocities", v, "must be absent with /shear/velocity (give one of them)");
    if (!v.is_array() || v.empty())
        r.error("/shear/velocities", v, "must be a non-empty list of speeds > 0 (L0/t0)");
    for (size_t k = 0; v.is_array() && k < v.size(); ++k) {
        if (!v[k].is_number() || !(v[k].get<double>() > 0))
            r.error("/shear/velocities/" + std::to_string(k), v[k], "must be > 0 (L0/t0)");
        else if (std::find(x.velocities.begin(), x.velocities.end(), v[k].get<double>()) !=
                 x.velocities.end())
            r.error("/shear/velocities/" + std::to_string(k), v[k],
                    "must differ from the other speeds");
        else
            x.velocities.push_back(v[k].get<double>());
    }
    std::sort(x.velocities.begin(), x.velocities.end());
    if (!x.velocities.empty()) x.velocity = x.velocities.front();
}

// shear.drive_distance (an alternative to duration) and shear.servo_gain: a number for every
// reference, or "auto", the rule of plan/shear_cells.hpp per pressure and speed (the default with
// velocities), with an optional cap servo_gain_max.
void read_distance_and_gain(JsonReader& r, const json& sh, Shear& x) {
    if (sh.contains("drive_distance")) {
        if (sh.contains("duration"))
            r.error("/shear/drive_distance", sh.at("drive_distance"),
                    "must be absent with /shear/duration (give one of them: the duration of a "
                    "speed V is drive_distance / V)");
        x.drive_distance =
            r.number(sh, "/shear", "drive_distance", std::nullopt, positive("L0 of drive"));
        if (x.drive_distance > 0) x.duration = x.drive_distance / x.velocity;
    }
    const json gain = sh.value("servo_gain", json());
    x.servo_gain_per_cell = gain == "auto" || (gain.is_null() && !x.velocities.empty());
    if (gain.is_string() && gain != "auto")
        r.error("/shear/servo_gain", gain,
                "must be a gain > 0 (L0/(t0 force)) or \"auto\" (per pressure and speed)");
    else if (!x.servo_gain_per_cell)
        x.servo_gain = r.number(sh, "/shear", "servo_gain", x.servo_gain, positive());
    if (sh.contains("servo_gain_max")) {
        x.servo_gain_max = r.number(sh, "/shear", "servo_gain_max", std::nullopt, positive());
        if (!x.servo_gain_per_cell)
            r.error("/shear/servo_gain_max", sh.at("servo_gain_max"),
                    "caps the gains of \"servo_gain\": \"auto\" only (absent with a given gain)");
    }
}

void read_shear(JsonReader& r, const json& doc, Shear& x) {
    const json sh = doc.value("shear", json::object());
    if (!r.object(sh, "/shear",
                  {"velocity", "velocities", "ramp_time", "duration", "drive_distance", "damping",
                   "servo_gain", "servo_gain_max", "max_speed", "checkpoint_every",
                   "fork_checkpoint_every", "sample_every", "materials"}))
        return;
    x.velocity = r.number(sh, "/shear", "velocity", x.velocity, positive("L0/t0"));
    read_velocities(r, sh, x);
    x.ramp_time = r.number(sh, "/shear", "ramp_time", x.ramp_time, non_negative("t0"));
    x.duration = r.number(sh, "/shear", "duration", x.duration, positive("t0"));
    read_distance_and_gain(r, sh, x);
    x.damping = r.number(sh, "/shear", "damping", x.damping, non_negative("1/t0"));
    x.max_speed = r.number(sh, "/shear", "max_speed", x.max_speed, positive("L0/t0"));
    x.checkpoint_every =
        r.number(sh, "/shear", "checkpoint_every", x.checkpoint_every, positive("t0"));
    x.fork_checkpoint_every = r.number(sh, "/shear", "fork_checkpoint_every",
                                       x.fork_checkpoint_every, non_negative("t0"));
    // Not below the regular spacing, the extra checkpoints add none (docs/reference/campaign.md).
    if (x.fork_checkpoint_every >= x.checkpoint_every) x.fork_checkpoint_every = 0.0;
    x.sample_every = r.integer(sh, "/shear", "sample_every", x.sample_every, 1);
    if (sh.contains("materials")) x.materials = sh.at("materials");
}

void read_vibration(JsonReader& r, const json& doc, VibrationSpec& x) {
    const json v = doc.value("vibration", json::object());
    if (!r.object(v, "/vibration", {"frequency", "tau", "duration", "fork_lead"})) return;
    x.frequency = r.number(v, "/vibration", "frequency", x.frequency, positive("1/t0"));
    x.tau = r.number(v, "/vibration", "tau", x.tau, positive("t0"));
    x.duration = r.number(v, "/vibration", "duration", x.duration, non_negative("t0"));
    x.fork_lead = r.number(v, "/vibration", "fork_lead", x.fork_lead, positive("t0"));
    if (x.fork_lead < 10 * x.tau)
        r.error("/vibration/fork_lead", v.value("fork_lead", json(x.fork_lead)),
                "must be >= 10 tau (" + std::to_string(10 * x.tau) +
                    ") so that the drive starts below 1e-8 A");
}

// The amplitudes, sorted, with the control A = 0 added.
void read_amplitudes(JsonReader& r, const json& doc, Spec& s) {
    const json amps = doc.value("amplitudes", json());
    if (!amps.is_array() || amps.empty())
        r.error("/amplitudes", amps,
                "must be a non-empty list of amplitudes >= 0 (L0) (or absent with "
                "vibration_times: a study of references only)");
    for (size_t k = 0; amps.is_array() && k < amps.size(); ++k) {
        const json& a = amps[k];
        if (!a.is_number() || a.get<double>() < 0 || a.get<double>() > 1.0)
            r.error("/amplitudes/" + std::to_string(k), a, "must be in [0, 1] (L0)");
        else
            s.amplitudes.push_back(a.get<double>());
    }
    s.amplitudes.push_back(0.0);
    std::sort(s.amplitudes.begin(), s.amplitudes.end());
    s.amplitudes.erase(std::unique(s.amplitudes.begin(), s.amplitudes.end()), s.amplitudes.end());
}

// One rule: {"times": [...]} or {"count": N, "after": T}.
void read_times_rule(JsonReader& r, const json& o, const std::string& path, TimesRule& rule) {
    if (o.contains("times")) {
        const json& t = o.at("times");
        if (!t.is_array() || t.empty())
            r.error(path + "/times", t,
                    "must be a non-empty list of times (t0 after the start of shear)");
        for (size_t k = 0; t.is_array() && k < t.size(); ++k) {
            if (!t[k].is_number() || t[k].get<double>() <= 0)
                r.error(path + "/times/" + std::to_string(k), t[k],
                        "must be > 0 (t0 after the start of shear)");
            else
                rule.listed.push_back(t[k].get<double>());
        }
        for (const char* key : {"count", "after", "pick"})  // only for times to be picked
            if (o.contains(key))
                r.error(path + "/" + key, o.at(key),
                        "must be absent with \"times\" (listed times are not picked)");
    } else {
        rule.count = static_cast<int>(r.integer(o, path, "count", std::nullopt, 1));
        rule.after = r.number(o, path, "after", 1.0, positive("t0 after the start of shear"));
        const json pick = o.value("pick", json("finished"));
        if (pick != "finished" && pick != "online")
            r.error(path + "/pick", pick,
                    "must be \"finished\" (from the finished reference, the default) or "
                    "\"online\" (from the part of the reference already run)");
        rule.online = pick == "online";
    }
}

// vibration_times: one rule for every pressure, or a list of rules with "pressure_MPa"; listed
// times must leave room for the fork before and the window after.
void read_vibration_times(JsonReader& r, const json& doc, Spec& s) {
    const json vt = doc.value("vibration_times", json());
    s.times.assign(s.pressures_mpa.size(), TimesRule{});
    if (vt.is_object()) {
        r.object(vt, "/vibration_times", {"count", "after", "times", "pick"});
        TimesRule rule;
        read_times_rule(r, vt, "/vibration_times", rule);
        s.times.assign(s.pressures_mpa.size(), rule);
    } else if (vt.is_array()) {
        std::vector<bool> have(s.pressures_mpa.size(), false);
        for (size_t k = 0; k < vt.size(); ++k) {
            const std::string path = "/vibration_times/" + std::to_string(k);
            if (!r.object(vt[k], path, {"pressure_MPa", "count", "after", "times", "pick"}))
                continue;
            const double p = r.number(vt[k], path, "pressure_MPa", std::nullopt, positive("MPa"));
            const auto it = std::find(s.pressures_mpa.begin(), s.pressures_mpa.end(), p);
            if (it == s.pressures_mpa.end()) {
                r.error(path + "/pressure_MPa", vt[k].value("pressure_MPa", json()),
                        "must be one of /pressures_MPa");
                continue;
            }
            read_times_rule(r, vt[k], path, s.times[it - s.pressures_mpa.begin()]);
            have[it - s.pressures_mpa.begin()] = true;
        }
        for (size_t k = 0; k < have.size(); ++k)
            if (!have[k])
                r.error("/vibration_times",
                        "no entry for pressure " + std::to_string(s.pressures_mpa[k]) + " MPa");
    } else {
        r.error("/vibration_times", vt,
                "must be {\"count\": N, \"after\": T}, {\"times\": [...]} or a list of those with "
                "pressure_MPa");
    }
    for (size_t k = 0; k < s.times.size(); ++k)
        for (double t : s.times[k].listed)
            if (t < s.vibration.fork_lead || t + 0.1 > s.shear.duration)
                r.error("/vibration_times",
                        "time " + std::to_string(t) + " at " + std::to_string(s.pressures_mpa[k]) +
                            " MPa must lie in [fork_lead, shear duration - 0.1] = [" +
                            std::to_string(s.vibration.fork_lead) + ", " +
                            std::to_string(s.shear.duration - 0.1) + "]");
}

// Twins, the extension past the window.
void read_controls(JsonReader& r, const json& doc, Spec& s) {
    s.twins = static_cast<int>(r.integer(doc, "", "twins", 0, 0));
    if (s.twins > 10)
        r.error("/twins", doc.value("twins", json()), "must be an integer in [0, 10]");
    s.twin_nudge = r.number(doc, "", "twin_nudge", s.twin_nudge, in_range(1e-15, 1e-6, "L0"));
    s.extension = r.number(doc, "", "extension", s.extension, non_negative("t0"));
}

void read_clock_advance(JsonReader& r, const json& doc, Spec& s) {
    const json ca = doc.value("clock_advance", json());
    if (ca.is_null() || !r.object(ca, "/clock_advance",
                                  {"pressure_MPa", "amplitudes", "margin", "horizon", "times"}))
        return;
    auto& clock = s.clock;
    clock.pressure_mpa =
        r.number(ca, "/clock_advance", "pressure_MPa", std::nullopt, positive("MPa"));
    if (std::find(s.pressures_mpa.begin(), s.pressures_mpa.end(), clock.pressure_mpa) ==
        s.pressures_mpa.end())
        r.error("/clock_advance/pressure_MPa", ca.value("pressure_MPa", json()),
                "must be one of /pressures_MPa");
    const json& listed = ca.value("amplitudes", json());
    if (!listed.is_array() || listed.empty())
        r.error("/clock_advance/amplitudes", listed,
                "must be a non-empty list of the campaign's amplitudes (L0)");
    for (size_t k = 0; listed.is_array() && k < listed.size(); ++k) {
        const double a = listed[k].is_number() ? listed[k].get<double>() : -1.0;
        if (!(a > 0) ||
            std::find(s.amplitudes.begin(), s.amplitudes.end(), a) == s.amplitudes.end())
            r.error("/clock_advance/amplitudes/" + std::to_string(k), listed[k],
                    "must be one of /amplitudes (> 0)");
        else
            clock.amplitudes.push_back(a);
    }
    clock.margin = r.number(ca, "/clock_advance", "margin", clock.margin, positive("t0"));
    clock.horizon = r.number(ca, "/clock_advance", "horizon", clock.horizon, positive("t0"));
    clock.times = static_cast<int>(r.integer(ca, "/clock_advance", "times", 0, 0));
    const auto at = std::find(s.pressures_mpa.begin(), s.pressures_mpa.end(), clock.pressure_mpa);
    if (clock.times > 0 && at != s.pressures_mpa.end()) {
        const TimesRule& rule = s.times[at - s.pressures_mpa.begin()];
        if (!rule.listed.empty() || rule.online)
            r.error("/clock_advance/times", ca.value("times", json()),
                    "needs vibration times picked at pressure_MPa from the finished reference, not "
                    "listed or picked online (or 0)");
        else if (clock.times > rule.count)
            r.error("/clock_advance/times", ca.value("times", json()),
                    "must be at most the count of vibration times at pressure_MPa (" +
                        std::to_string(rule.count) + ")");
    }
}

// The protocol drives the outer sheets by name.
void check_boundary_sets(const Spec& s, const std::string& origin) {
    for (const char* key : {"substrate_outer", "driver_outer"}) {
        bool found = false;
        for (const json& b : s.scene.value("boundary_sets", json::array()))
            found = found || b.value("name", "") == key;
        if (!found)
            throw ConfigError(origin + ": /scene: the scene must define a boundary set named \"" +
                              key + "\" (the outer sheet of the " +
                              (std::string(key) == "driver_outer" ? "driving block" : "substrate") +
                              ")");
    }
}

// A study of references only: neither amplitudes nor vibration_times. Its keys of perturbed runs
// are refused (they would do nothing); several speeds need such a study.
void read_study_kind(JsonReader& r, const json& doc, Spec& s) {
    s.references_only =
        doc.is_object() && !doc.contains("amplitudes") && !doc.contains("vibration_times");
    if (s.references_only) {
        for (const char* key : {"vibration", "twins", "twin_nudge", "extension", "clock_advance"})
            if (doc.contains(key))
                r.error(std::string("/") + key, doc.at(key),
                        "must be absent in a study of references only (no amplitudes, no "
                        "vibration_times): it has no perturbed runs");
        s.times.assign(s.pressures_mpa.size(), TimesRule{});
        return;
    }
    if (s.shear.velocities.size() > 1)
        r.error("/shear/velocities", doc.at("shear").at("velocities"),
                "several speeds need a study of references only (leave out amplitudes and "
                "vibration_times), or give one speed");
}

}  // namespace

Spec read_spec(const std::string& path) {
    const Document d = load_campaign(path, 0);
    return parse_spec(d.doc, path, d.folder);
}

Spec parse_spec(const json& doc, const std::string& origin, const std::string& folder) {
    JsonReader r(origin);
    Spec s;
    s.file = origin;
    if (!r.object(doc, "",
                  {"name", "description", "scene", "pressures_MPa", "consolidation", "shear",
                   "vibration", "amplitudes", "vibration_times", "twins", "twin_nudge", "extension",
                   "threads_per_run", "clock_advance"}))
        r.finish();
    s.name = r.string(doc, "", "name", std::nullopt);
    if (!s.name.empty() && s.name.find_first_of("/\\ ") != std::string::npos)
        r.error("/name", doc.value("name", json()), "must be a plain name (no spaces or slashes)");
    s.description = r.string(doc, "", "description", "");
    read_scene(r, doc, folder, s);
    read_pressures(r, doc, s);
    read_consolidation(r, doc, s.consolidation);
    read_shear(r, doc, s.shear);
    read_study_kind(r, doc, s);
    if (!s.references_only) {
        read_vibration(r, doc, s.vibration);
        read_amplitudes(r, doc, s);
        read_vibration_times(r, doc, s);
        read_controls(r, doc, s);
        read_clock_advance(r, doc, s);
    }
    s.threads_per_run = static_cast<int>(r.integer(doc, "", "threads_per_run", 0, 0));
    r.finish();

    check_boundary_sets(s, origin);
    s.canonical = doc;
    s.canonical["scene"] = s.scene;  // hash the scene's content, not its path
    return s;
}

}  // namespace gouge::campaign
