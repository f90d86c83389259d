// Fuzz targets of the JSON readers: scenes, drive patches, campaigns.

#include "campaign/spec.hpp"
#include "core/errors.hpp"
#include "io/drive_reader.hpp"
#include "io/json_reader.hpp"
#include "io/scene_loader.hpp"
#include "targets/scratch.hpp"
#include "targets/targets.hpp"

namespace gouge::fuzz {

namespace {

// Bytes as JSON through the readers' own parser; null if they do not parse.
nlohmann::json parse(const std::uint8_t* data, std::size_t size) {
    JsonReader r("fuzz.json");
    const nlohmann::json doc = r.parse(text(data, size));
    return r.ok() ? doc : nlohmann::json();
}

// A generated layer costs seconds even when small: the scene target reads everything but the
// generator, whose own input checks are tested in tests/unit.
void without_generation(nlohmann::json& doc) {
    if (doc.is_object() && doc.contains("particles") && doc["particles"].is_object())
        doc["particles"].erase("generate");
}

}  // namespace

void scene_json(const std::uint8_t* data, std::size_t size) {
    nlohmann::json doc = parse(data, size);
    if (doc.is_null()) return;
    without_generation(doc);
    try {
        LoadedScene s = load_scene(doc, "fuzz.json", "/nonexistent");
        (void)check_time_step(s.sim, s.dt_safety, "fuzz.json");
    } catch (const ConfigError&) {
    } catch (const IoError&) {
    }
}

void drive_patch(const std::uint8_t* data, std::size_t size) {
    const nlohmann::json patch = parse(data, size);
    if (patch.is_null()) return;
    // A small scene with one boundary set, as a fork would find it.
    static const nlohmann::json scene = nlohmann::json::parse(R"({
        "particles": {"inline": [[1, 0.5, 0.5, 0.5, 0.45, 0, 0, 0, 0, 0, 0, 0],
                                 [2, 1.5, 0.5, 0.5, 0.45, 0, 0, 0, 0, 0, 0, 0],
                                 [3, 0.5, 1.5, 0.5, 0.45, 0, 0, 0, 0, 0, 0, 0]]},
        "box": {"periodic_x": false},
        "materials": [{"between": ["gouge", "gouge"], "law": "hooke_cundall_strack",
                       "kn": 5.954e7, "ks": 5.954e7, "mu_static": 0.4, "mu_dynamic": 0.4}],
        "boundary_sets": [{"name": "bottom", "select": {"ids": [1, 2]}}],
        "run": {"dt": 1.5e-5, "steps": 10}})");
    try {
        LoadedScene s = load_scene(scene, "scene.json", ".");
        apply_drive_patch(s.sim, patch, "fuzz.json");
        s.sim.prepare();
        s.sim.advance(3);
    } catch (const ConfigError&) {
    } catch (const IoError&) {
    } catch (const NumericalError&) {
    }
}

void campaign_json(const std::uint8_t* data, std::size_t size) {
    nlohmann::json doc = parse(data, size);
    if (doc.is_null()) return;
    try {
        // Scenes named by the campaign are read from the repository's campaigns/ folder.
        campaign::parse_spec(doc, "fuzz.json", std::string(GOUGE_SOURCE_DIR) + "/campaigns");
    } catch (const ConfigError&) {
    } catch (const IoError&) {
    }
}

}  // namespace gouge::fuzz
