#pragma once
// Scene JSON -> a ready Simulation. The keys are documented in docs/reference/scene.md; every
// problem is reported together, naming the file, the JSON path and what was expected.

#include "engine/runner.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace gouge {

// The guard refuses dt > dt_safety x sqrt(m/k) by default at 0.75: on the paper scene both
// integrators blow up at 1.3 and run at 1.2, and symplectic Euler heats the layer from 0.9
// (docs/results/fidelity.md, "Stability"); the paper's step is 0.34. Past
// StabilityEstimate::estimate_dt (0.55 there) it warns.
inline constexpr double default_dt_safety = 0.75;

struct LoadedScene {
    Simulation sim;
    nlohmann::json scene;    // the scene as given (particles inlined), kept in run files
    std::int64_t steps = 0;  // steps the scene asks for (run.steps or run.until)
    double dt_safety = default_dt_safety;  // refuse dt > dt_safety * critical dt unless forced
    std::optional<SettleRule> settle;      // run.settle: stop once consolidated
};

struct LoadOptions {
    bool force = false;  // lift the memory guard of io/cost_guard.hpp on generated particles
};

// Reads the scene file. Particle files are resolved relative to the scene file's folder.
LoadedScene load_scene(const std::string& path, const LoadOptions& options = {});
// Same, from a parsed document (`origin` names it in messages; `folder` resolves relative paths).
LoadedScene load_scene(const nlohmann::json& doc, const std::string& origin,
                       const std::string& folder, const LoadOptions& options = {});

// Refuses a dt above the safety fraction of the critical step (ConfigError naming the particle),
// or below min_dt_fraction of it.
inline constexpr double min_dt_fraction = 1e-6;
// Returns a one-line warning (empty if none) when dt is past the pessimistic estimate
// (StabilityEstimate::estimate_dt) but within what the guard accepts.
std::string check_time_step(const Simulation& sim, double dt_safety, const std::string& origin);

// The area the normal stress is measured over: /observe/area when the scene gives a number there,
// else the box's X length times the gap between its two Z walls; nullopt when neither is known.
// The loader's default and the campaign's servo-gain rule both take it from here.
std::optional<double> scene_stress_area(const nlohmann::json& scene);

}  // namespace gouge
