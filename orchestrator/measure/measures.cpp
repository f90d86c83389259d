#include "measure/measures.hpp"

#include "core/errors.hpp"
#include "measure/weakening.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace gouge::measure {

namespace {

// The paired samples over W and the extension: mu_ref - mu_pert, and R_s,pert - R_s,ref where
// both are finite; and the terms of E summed over the extension.
struct PairedSamples {
    const std::vector<double>&t_all, &dmu, &t_rs, &drs;
    double energy_after;
};

// The measures of weakening (measure/weakening.hpp) from the paired samples.
void measure_weakening(db::Measures& m, const PairedSamples& p, double wb, double we,
                       double period) {
    // The run ends at the step nearest xe: the extension is measured up to its last sample.
    m.extension_end = p.t_all.back();
    m.friction_drop_cycle = max_moving_mean(p.t_all, p.dmu, cycle_periods * period, wb, we);
    if (m.extension_end > we + time_slack) {
        m.friction_deficit = interval_mean(p.t_all, p.dmu, we, m.extension_end);
        if (!p.t_rs.empty())
            m.rs_excess_end =
                interval_mean(p.t_rs, p.drs, we, std::min(m.extension_end, p.t_rs.back()));
        m.energy_release_after = p.energy_after;
    }
    if (!p.drs.empty()) m.rs_excess_peak = *std::max_element(p.drs.begin(), p.drs.end());
}

}  // namespace

db::Measures against_control(const Series& pert, const Series& ref, double wb, double we,
                             double sigma_n, double xe, double period) {
    const auto& tp = pert.column("time");
    const auto& sp = pert.column("step");
    const auto& sr = ref.column("step");
    std::map<double, size_t> ref_at;  // step -> row
    for (size_t k = 0; k < sr.size(); ++k) ref_at[sr[k]] = k;
    const auto &mu_p = pert.column("mu"), &mu_r = ref.column("mu");
    const auto &k_p = pert.column("kinetic_energy"), &k_r = ref.column("kinetic_energy");
    const auto &rs_p = pert.column("slip_stick_ratio"), &rs_r = ref.column("slip_stick_ratio");
    const auto& drive = pert.column("drive_x");
    const auto& thick = pert.column("thickness");

    db::Measures m;
    m.window_begin = wb;
    m.window_end = we;
    m.friction_drop = -std::numeric_limits<double>::infinity();
    double mu_min = std::numeric_limits<double>::infinity();
    bool first = true;
    size_t paired = 0;
    double prev_t = NAN, prev_drive = NAN;
    m.rs_peak = m.rs_ref_peak = 0;
    std::vector<double> t_all, dmu, t_rs, drs;  // paired samples over W and the extension
    double energy_after = 0;
    for (size_t k = 0; k < tp.size(); ++k) {
        const double t = tp[k];
        if (t < wb - time_slack || t > std::max(we, xe) + time_slack) continue;
        const auto it = ref_at.find(sp[k]);
        if (it == ref_at.end()) continue;
        const size_t j = it->second;
        t_all.push_back(t);
        dmu.push_back(mu_r[j] - mu_p[k]);
        if (std::isfinite(rs_p[k]) && std::isfinite(rs_r[j])) {
            t_rs.push_back(t);
            drs.push_back(rs_p[k] - rs_r[j]);
        }
        double de = 0, di = 0;  // this sample's terms of E and of the integral of K_pert - K_ref
        if (std::isfinite(prev_t) && t > prev_t) {
            const double dt = t - prev_t;
            const double gammadot = (drive[k] - prev_drive) / dt / thick[k];
            const double dk = k_p[k] - k_r[j];
            de = dk * gammadot * dt;
            di = dk * dt;
        }
        prev_t = t;
        prev_drive = drive[k];
        if (t > we + time_slack) {  // the extension after W
            energy_after += de;
            continue;
        }
        if (first) {
            m.mu_start = mu_r[j];
            m.friction_drop_start = mu_p[k];
            first = false;
        }
        ++paired;
        m.friction_drop = std::max(m.friction_drop, mu_r[j] - mu_p[k]);
        mu_min = std::min(mu_min, mu_p[k]);
        if (std::isfinite(rs_p[k])) m.rs_peak = std::max(m.rs_peak, rs_p[k]);
        if (std::isfinite(rs_r[j])) m.rs_ref_peak = std::max(m.rs_ref_peak, rs_r[j]);
        m.rs_final = rs_p[k];
        m.energy_release += de;
        m.energy_integral += di;
    }
    if (paired < 2)
        throw NumericalError("measures: the perturbed and reference series share " +
                             std::to_string(paired) + " samples in the window [" +
                             std::to_string(wb) + ", " + std::to_string(we) + "]");
    m.friction_drop_start -= mu_min;
    m.stress_drop = m.friction_drop * sigma_n;

    measure_weakening(m, {t_all, dmu, t_rs, drs, energy_after}, wb, we, period);
    return m;
}

}  // namespace gouge::measure
