#pragma once
// A campaign: the paper's study as data (campaigns/README.md documents every key). Parsed once
// and validated; every problem is reported with the file, the JSON path and what was expected.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace gouge::campaign {

struct Consolidation {
    double servo_gain = 1e-6, max_speed = 2.0, damping = 100.0;
    double max_time = 20.0;  // t0; not settling by then fails the run (unless at_limit)
    double tolerance = 0.01, kinetic_energy = 1e-7, hold = 0.05;
    std::string at_limit = "fail";  // or "accept_stress": see gouge::SettleRule
    nlohmann::json materials;       // optional override during consolidation (null: the scene's)
};

struct Shear {
    double velocity = 0.004, ramp_time = 0.5, duration = 20.0, damping = 0.0;
    double servo_gain = 1e-6, max_speed = 0.1, checkpoint_every = 2.0;
    // Several shear speeds (`velocities`, ascending; a study of references only when there are
    // more than one): one reference per pressure and speed. Holds `velocity` alone without them.
    std::vector<double> velocities;
    // The drive distance D (L0; NaN: none): each reference then shears for D / V, and `duration`
    // is D / velocity.
    double drive_distance = NAN;
    // The servo gain of each (pressure, speed) from the rule of plan/shear_cells.hpp
    // (`"servo_gain": "auto"`, the default with `velocities`) instead of one `servo_gain`.
    bool servo_gain_per_cell = false;
    double servo_gain_max = NAN;  // a cap on the rule's gains (NaN: none)
    // Extra checkpoints for the forks' catch-up (0: none). Those no fork starts from are deleted
    // once the vibration times are picked; the checkpoint_every ones stay.
    double fork_checkpoint_every = 0.0;
    std::int64_t sample_every = 100;
    nlohmann::json materials;  // optional: the materials for shear (null: the scene's)
};

struct VibrationSpec {
    double frequency = 1000.0, tau = 0.01, duration = 0.02;
    double fork_lead = 0.1;  // fork at t' - fork_lead (the drive is < 1e-8 A there)
    // Where the runs of vibration time t' fork from the reference: the fork point's time.
    double fork_time(double t_prime) const { return t_prime - fork_lead; }
};

// Vibration times per pressure: listed, or picked from the reference's mu(t).
struct TimesRule {
    std::vector<double> listed;  // empty: pick
    int count = 0;
    double after = 0.0;  // earliest t' as time after the start of shear (t0)
    // "pick": "online": picked from the part of the running reference already run, one per equal
    // part of the shear (plan/pick_times.hpp: online_part); default: from the finished reference.
    bool online = false;
};

// The clock advance at stick-slip (optional): at one pressure, the perturbed runs of these
// amplitudes and the control's twins continue past the extension until `margin` after the
// reference's next slip (when it comes within `horizon` of the extension's end), and record when
// their own next slip came (docs/reference/database.md). The control is the reference bit for bit:
// its advance is 0 without running it longer. `times` of the pressure's picked vibration times are
// placed where the reference's next slip starts within `horizon` after the extension's end (plan/
// pick_times.hpp), so that the advance is measured at all.
struct ClockAdvance {
    double pressure_mpa = NAN;       // NaN: off
    std::vector<double> amplitudes;  // L0, each one of the campaign's amplitudes
    double margin = 0.2;             // t0 past the reference's next slip
    double horizon = 1.0;            // t0 past the extension at most
    int times = 0;                   // vibration times picked just before a slip
    bool covers(double pressure, double amplitude, bool twin) const {
        return std::abs(pressure - pressure_mpa) < 1e-9 &&
               (twin ||
                std::find(amplitudes.begin(), amplitudes.end(), amplitude) != amplitudes.end());
    }
};

struct Spec {
    std::string name, description;
    std::string file;      // where it was read from
    nlohmann::json scene;  // the scene document, particle files resolved
    std::string scene_folder;
    std::vector<double> pressures_mpa;
    Consolidation consolidation;
    Shear shear;
    VibrationSpec vibration;
    std::vector<double> amplitudes;  // L0; 0 (the control) is always added
    std::vector<TimesRule> times;    // one per pressure
    // Twins: per vibration time, this many amplitude-0 forks with the most loaded gouge particle
    // moved by k * twin_nudge in X (k = 1..twins): their spread against the control is the chaos
    // floor.
    int twins = 0;
    double twin_nudge = 1e-12;  // L0
    double extension = 0.1;     // t0 every perturbed run continues past the window W
    int threads_per_run = 0;    // 0: cores / jobs
    // From `--skin`, not the campaign file: > 0 sets the pair list's skin of every stage. A speed
    // setting (Simulation::set_skin), not part of the campaign's identity or hash.
    double skin = 0;
    ClockAdvance clock;
    // A study of references only (neither `amplitudes` nor `vibration_times`): consolidations and
    // reference shears, classified by regime (measure/regime_class.hpp), no perturbed runs.
    bool references_only = false;
    nlohmann::json canonical;  // the whole spec, canonical, for hashing
};

Spec read_spec(const std::string& path);
Spec parse_spec(const nlohmann::json& doc, const std::string& origin, const std::string& folder);

}  // namespace gouge::campaign
