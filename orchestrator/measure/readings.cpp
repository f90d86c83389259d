#include "measure/readings.hpp"

#include "measure/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace gouge::measure {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

MuReading summarise(const std::string& phase, const std::string& reading,
                    const std::vector<double>& t, const std::vector<double>& mu, double from,
                    double to) {
    MuReading r{phase, reading, from, to, 0, nan, nan, nan, nan};
    std::vector<double> v;
    for (size_t k = 0; k < t.size(); ++k)
        if (t[k] >= from - time_slack && t[k] <= to + time_slack && std::isfinite(mu[k]))
            v.push_back(mu[k]);
    if (v.empty()) return r;
    r.samples = static_cast<int>(v.size());
    double sum = 0, inside = 0;
    for (double x : v) {
        sum += x;
        inside += x >= paper_mu_low && x <= paper_mu_high;
    }
    r.mean = sum / static_cast<double>(v.size());
    r.in_range = inside / static_cast<double>(v.size());
    r.p5 = percentile(v, 5);
    r.p95 = percentile(v, 95);
    return r;
}

// The four readings of mu, sample by sample.
std::map<std::string, std::vector<double>> mu_columns(const Series& s) {
    const auto &tau = s.column("shear_stress"), &sigma = s.column("normal_stress");
    const auto &tau_b = s.column("substrate_shear_stress"),
               &sigma_b = s.column("substrate_normal_stress");
    std::map<std::string, std::vector<double>> out;
    for (size_t k = 0; k < tau.size(); ++k) {
        out["driver"].push_back(s.column("mu")[k]);
        out["mean_normal"].push_back(tau[k] / (0.5 * (sigma[k] + sigma_b[k])));
        out["sum_normal"].push_back(tau[k] / (sigma[k] + sigma_b[k]));
        out["substrate"].push_back(tau_b[k] / sigma_b[k]);
    }
    return out;
}

}  // namespace

std::vector<MuReading> mu_readings(const Series& ref) {
    const auto& t = ref.column("time");
    const auto& drive = ref.column("drive_x");
    const auto& mu = ref.column("mu");
    size_t first = 0;  // the series starts with the consolidation's last samples
    while (first < t.size() && drive[first] == drive.front()) ++first;
    if (first + 1 >= t.size()) return {};
    double t_peak = t[first], mu_peak = -std::numeric_limits<double>::infinity();
    for (size_t k = first; k < t.size(); ++k)
        if (mu[k] > mu_peak) mu_peak = mu[k], t_peak = t[k];
    const double steady_from = 0.5 * (t[first] + t.back());
    std::vector<MuReading> out;
    for (const auto& [name, values] : mu_columns(ref)) {
        out.push_back(summarise("loading", name, t, values, t[first], t_peak));
        out.push_back(summarise("steady", name, t, values, steady_from, t.back()));
    }
    return out;
}

bool supported_by_definition(const std::string& reading) {
    return reading == "driver" || reading == "mean_normal" || reading == "substrate";
}

bool offered(const MuReading& steady) {
    return steady.phase == "steady" && supported_by_definition(steady.reading) &&
           steady.samples > 0 && steady.p5 >= paper_mu_low && steady.p95 <= paper_mu_high;
}

std::vector<GroupExcess> group_excess(const Series& pert, const Series& control, double wb,
                                      double we, double xe) {
    const auto &tp = pert.column("time"), &sp = pert.column("step");
    const auto& sc = control.column("step");
    std::map<double, size_t> control_at;  // step -> row
    for (size_t k = 0; k < sc.size(); ++k) control_at[sc[k]] = k;
    std::vector<GroupExcess> out;
    for (const std::string group :
         {"all", "gouge_gouge", "gouge_hcp", "gouge_roughness", "gouge_block"}) {
        const std::string column =
            group == "all" ? "slip_stick_ratio" : "slip_stick_ratio_" + group;
        const auto &rp = pert.column(column), &rc = control.column(column);
        GroupExcess g{group, nan, nan};
        for (size_t k = 0; k < tp.size(); ++k) {
            if (tp[k] < wb - time_slack || tp[k] > std::max(we, xe) + time_slack) continue;
            const auto it = control_at.find(sp[k]);
            if (it == control_at.end() || !std::isfinite(rp[k])) continue;
            if (tp[k] <= we + time_slack)
                g.rs_peak = std::isnan(g.rs_peak) ? rp[k] : std::max(g.rs_peak, rp[k]);
            if (!std::isfinite(rc[it->second])) continue;
            const double d = rp[k] - rc[it->second];
            g.rs_excess_peak = std::isnan(g.rs_excess_peak) ? d : std::max(g.rs_excess_peak, d);
        }
        out.push_back(g);
    }
    return out;
}

}  // namespace gouge::measure
