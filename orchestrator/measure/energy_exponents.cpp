// energy-exponents (measure/reading_tables.hpp): per reading of E, the exponent b of E ∝ Δτ^b
// per pressure and over all pressures, for all events and for those above the twins' floor, with
// E's threshold amplitude per pressure.
#include "measure/power_law.hpp"
#include "measure/reading_tables.hpp"
#include "measure/table_values.hpp"
#include "measure/thresholds.hpp"
#include "measure/weakening.hpp"

#include <array>
#include <cmath>
#include <map>
#include <set>

namespace gouge::measure {

namespace {

using Choice = std::array<std::string, 4>;  // k_series, background, thickness, span

// One perturbed run under one reading (a row of db::query_energy_reading_rows).
struct Event {
    double pressure = 0;
    int time = 0;
    double t_prime = 0, amplitude = 0;
    bool twin = false;
    double stress_drop = 0, energy = 0;
};

// 3 x the RMS of the twins' E per (pressure, vibration time).
std::map<std::pair<double, int>, double> floors(const std::vector<Event>& events) {
    std::map<std::pair<double, int>, std::vector<double>> twins;
    for (const Event& e : events)
        if (e.twin) twins[{e.pressure, e.time}].push_back(e.energy);
    std::map<std::pair<double, int>, double> out;
    for (const auto& [key, v] : twins) out[key] = noise_factor * twin_spread(v);
    return out;
}

// The per-pressure threshold over the median of the times: {pressure: (floor, amplitude)}.
std::map<double, Threshold> median_thresholds(const std::vector<Event>& events) {
    std::vector<WeakeningRow> rows;
    for (const Event& e : events)
        rows.push_back({e.pressure, e.time, e.t_prime, e.amplitude, e.twin ? 1 : 0, NAN, e.energy});
    std::map<double, Threshold> out;
    for (const Threshold& t : thresholds(rows))
        if (t.measure == "energy_release" && !t.vibration_index) out[t.pressure_mpa] = t;
    return out;
}

PowerLawFit fit(const std::vector<Event>& events, double pressure, bool above_floor,
                const std::map<std::pair<double, int>, double>& floor) {
    std::vector<double> x, y;
    for (const Event& e : events) {
        if (e.twin || !(e.amplitude > 0)) continue;
        if (std::isfinite(pressure) && std::abs(e.pressure - pressure) > 1e-9) continue;
        if (above_floor) {
            const auto f = floor.find({e.pressure, e.time});
            if (f == floor.end() || !(e.energy > f->second)) continue;
        }
        x.push_back(e.stress_drop);
        y.push_back(e.energy);
    }
    return power_law_fit(x, y);
}

void add_rows(db::Table& t, const Choice& c, const std::vector<Event>& events) {
    const auto floor = floors(events);
    const auto threshold = median_thresholds(events);
    std::set<double> pressures;
    for (const Event& e : events) pressures.insert(e.pressure);
    std::vector<double> each(pressures.begin(), pressures.end());
    each.push_back(NAN);  // all pressures together
    for (double p : each)
        for (const bool above : {false, true}) {
            const PowerLawFit f = fit(events, p, above, floor);
            const auto th = std::isfinite(p) ? threshold.find(p) : threshold.end();
            const bool has = th != threshold.end();
            t.rows.push_back(
                {db::finite(p), c[0], c[1], c[2], c[3], std::string(above ? "above_floor" : "all"),
                 static_cast<std::int64_t>(f.n), db::finite(f.b), db::finite(f.b_err),
                 db::finite(f.r2), has ? db::finite(th->second.floor) : db::Value(nullptr),
                 has && th->second.amplitude ? db::Value(*th->second.amplitude)
                                             : db::Value(nullptr)});
        }
}

}  // namespace

db::Table energy_exponent_table(const db::Table& rows) {
    std::map<Choice, std::vector<Event>> by_choice;
    for (const auto& r : rows.rows) {
        const Choice c = {std::get<std::string>(r[6]), std::get<std::string>(r[7]),
                          std::get<std::string>(r[8]), std::get<std::string>(r[9])};
        by_choice[c].push_back({number(r[0]), static_cast<int>(number(r[1])), number(r[2]),
                                number(r[3]), !is_null(r[4]), number(r[5]), number(r[11])});
    }
    db::Table t;
    t.columns = {"pressure_mpa", "k_series",  "background",  "thickness",
                 "span",         "selection", "n",           "b",
                 "b_err",        "r2",        "noise_floor", "threshold_amplitude"};
    for (const auto& [c, events] : by_choice) add_rows(t, c, events);
    return t;
}

}  // namespace gouge::measure
