#include "measure/readings.hpp"
#include "measure/regime_class.hpp"
#include "measure/slips.hpp"
#include "measure/weakening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace gouge::measure {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The samples of `s` in [from, to].
Series slice(const Series& s, double from, double to) {
    Series out(s.names);
    const auto& t = s.column("time");
    for (size_t k = 0; k < t.size(); ++k) {
        if (t[k] < from - time_slack || t[k] > to + time_slack) continue;
        for (size_t c = 0; c < s.columns.size(); ++c) out.columns[c].push_back(s.columns[c][k]);
    }
    return out;
}

struct Choice {
    std::string k_series, background, thickness, span;
};

// E of one choice: against_control's loop (its pairing by step, its first sample without a
// term), with K_0 the control's K at the step or the constant `k0`.
double energy(const Series& pert, const Series& control, const Choice& c, double k0, double wb,
              double we, double xe) {
    const std::string k_name = c.k_series == "total" ? "kinetic_energy" : "kinetic_energy_bulk";
    const auto &tp = pert.column("time"), &sp = pert.column("step");
    const auto &k_p = pert.column(k_name), &k_c = control.column(k_name);
    const auto& drive = pert.column("drive_x");
    const auto& thick = pert.column(c.thickness == "blocks" ? "thickness" : "gouge_thickness");
    std::map<double, size_t> control_at;
    const auto& sc = control.column("step");
    for (size_t k = 0; k < sc.size(); ++k) control_at[sc[k]] = k;
    const double end = c.span == "W" ? we : std::max(we, xe);
    double e = 0, prev_t = NAN, prev_drive = NAN;
    for (size_t k = 0; k < tp.size(); ++k) {
        const double t = tp[k];
        if (t < wb - time_slack || t > std::max(we, xe) + time_slack) continue;
        const auto it = control_at.find(sp[k]);
        if (it == control_at.end()) continue;
        double de = 0;
        if (std::isfinite(prev_t) && t > prev_t) {
            const double dt = t - prev_t;
            const double gammadot = (drive[k] - prev_drive) / dt / thick[k];
            const double dk = k_p[k] - (c.background == "control" ? k_c[it->second] : k0);
            de = dk * gammadot * dt;
        }
        prev_t = t;
        prev_drive = drive[k];
        if (t <= end + time_slack) e += de;
    }
    return e;
}

}  // namespace

double k_background(const Series& ref, const std::string& k_column, double from, double to) {
    if (!std::isfinite(from) || !std::isfinite(to)) return nan;  // e.g. a drive that never moved
    const Series s = slice(ref, from, to);
    const auto& t = s.column("time");
    const auto& k = s.column(k_column);
    const auto events = slips(t, s.column("mu"));
    std::vector<double> outside;
    for (size_t n = 0; n < t.size(); ++n) {
        const bool in_slip = std::any_of(events.begin(), events.end(), [&](const auto& e) {
            return t[n] >= e.first - SlipRule{}.within && t[n] <= e.second + k_background_after;
        });
        if (!in_slip) outside.push_back(k[n]);
    }
    return median(outside);  // of the finite ones
}

std::vector<EnergyReading> energy_readings(const Series& pert, const Series& control,
                                           const Series& ref, double wb, double we, double xe) {
    const auto& t = ref.column("time");
    const auto& drive = ref.column("drive_x");
    size_t first = 0;  // the start of shear, as mu_readings finds it
    while (first < t.size() && drive[first] == drive.front()) ++first;
    const double steady_from = first < t.size() ? 0.5 * (t[first] + t.back()) : nan;
    std::vector<EnergyReading> out;
    for (const std::string k_series : {"total", "bulk"}) {
        const std::string k_name = k_series == "total" ? "kinetic_energy" : "kinetic_energy_bulk";
        const std::map<std::string, double> k0 = {
            {"control", nan},
            {"steady", t.empty() ? nan : k_background(ref, k_name, steady_from, t.back())},
            {"before", k_background(ref, k_name, wb - background_span, wb)}};
        for (const std::string background : {"control", "steady", "before"})
            for (const std::string thickness : {"blocks", "gouge"})
                for (const std::string span : {"W", "W+extension"}) {
                    const Choice c{k_series, background, thickness, span};
                    const double k = k0.at(background);
                    out.push_back({k_series, background, thickness, span, k,
                                   energy(pert, control, c, k, wb, we, xe)});
                }
    }
    return out;
}

}  // namespace gouge::measure
