#pragma once
// Prescribed motions of boundary sets from JSON, in scene files and in drive patches.
//
// A drive patch replaces the motions of named boundary sets of a running simulation (a fork):
//   {"boundary_sets": [{"name": "substrate_outer", "y": {"vibration": {...}}}],
//    "dense_windows": [[t0, t1]], "damping": 0, "materials": [...]}
// Each named set is first rebased (its reference positions become its current positions), so the
// new motion starts exactly where the old one left the set; axes not given are then fixed. A
// velocity ramp's "start" defaults to the current time. "nudge": {"particle": ID, "first_gouge"
// or "loaded_gouge", "dx": d, "dy": d, "dz": d} moves one free particle once, when the patch is
// applied (|d| <= 1e-3 L0): a twin of a run, differing from it at round-off level. A set given
// "tether": k becomes (or stays) tethered with that stiffness: its members, placed until now,
// are from then on free particles on springs to their anchors (boundary/boundary_set.hpp).

#include "engine/simulation.hpp"
#include "io/json_reader.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace gouge {

// Reads set[axis] ("x", "y", "z"): "fixed" or {"velocity", "initial_velocity", "ramp_time",
// "start", "vibration", "servo"}. Servo stresses are converted to loads with `area`. The servo of a
// tethered set places its anchors in balance each step: it takes no "gain" or "max_speed".
void read_motion(JsonReader& r, const nlohmann::json& set, const std::string& path, int axis,
                 AxisMotion& m, double area, double now, bool tethered = false);
// A set's "tether" (spring stiffness, > 0), or 0 when it has none; refused for a set that is one
// rigid body (`internal_forces` false: its members cannot move apart).
double read_tether(JsonReader& r, const nlohmann::json& set, const std::string& path,
                   bool internal_forces);

// A list of [begin, end] time windows (sampled at every step).
std::vector<std::pair<double, double>> read_windows(JsonReader& r, const nlohmann::json& windows,
                                                    const std::string& path);

void apply_drive_patch(Simulation& sim, const nlohmann::json& patch, const std::string& origin);

nlohmann::json read_json_file(const std::string& path);

}  // namespace gouge
