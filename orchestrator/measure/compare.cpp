#include "measure/compare.hpp"

#include "core/errors.hpp"
#include "measure/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace gouge::measure {

namespace {

using Key = std::pair<double, double>;  // pressure (MPa), amplitude (L0)

struct Summary {
    double median = NAN, slope = NAN;
    int times = 0;
};

double number(const db::Value& v) {
    if (auto* d = std::get_if<double>(&v)) return *d;
    if (auto* n = std::get_if<std::int64_t>(&v)) return static_cast<double>(*n);
    return NAN;
}

// Least-squares slope of y against x (NaN below two distinct x).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
    if (x.size() < 2) return NAN;
    double mx = 0, my = 0;
    for (size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
    mx /= static_cast<double>(x.size());
    my /= static_cast<double>(y.size());
    double sxy = 0, sxx = 0;
    for (size_t k = 0; k < x.size(); ++k) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
    }
    return sxx > 0 ? sxy / sxx : NAN;
}

// measure -> (pressure, amplitude) -> summary over the vibration times.
std::map<std::string, std::map<Key, Summary>> summarise(const db::Table& t) {
    auto column = [&](const std::string& name) {
        const auto it = std::find(t.columns.begin(), t.columns.end(), name);
        if (it == t.columns.end())
            throw ConfigError("campaign compare: the drop table has no column " + name);
        return static_cast<size_t>(it - t.columns.begin());
    };
    const size_t p = column("pressure_mpa"), a = column("amplitude"), s = column("shear_stress"),
                 twin = column("twin");
    std::map<std::string, std::map<Key, Summary>> out;
    for (const std::string& m : compared_measures()) {
        const size_t c = column(m);
        std::map<Key, std::pair<std::vector<double>, std::vector<double>>> by;  // stress, value
        for (const auto& row : t.rows) {
            const double amp = number(row[a]), value = number(row[c]);
            if (!(amp > 0) || !std::isnan(number(row[twin])) || std::isnan(value)) continue;
            auto& [stress, values] = by[{number(row[p]), amp}];
            stress.push_back(number(row[s]));
            values.push_back(value);
        }
        for (const auto& [key, sv] : by) {
            Summary& x = out[m][key];
            x.median = median(sv.second);
            x.slope = slope(sv.first, sv.second);
            x.times = static_cast<int>(sv.second.size());
        }
    }
    return out;
}

double sample_std(const std::vector<double>& v) {
    if (v.size() < 2) return NAN;
    double mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

db::Value cell(double v) {
    return std::isnan(v) ? db::Value(nullptr) : db::Value(v);
}

}  // namespace

const std::vector<std::string>& compared_measures() {
    static const std::vector<std::string> m = {
        "friction_drop", "friction_drop_cycle", "friction_deficit",
        "stress_drop",   "energy_release",      "energy_release_after",
        "rs_peak",       "rs_excess_peak",      "rs_excess_end"};
    return m;
}

db::Table compare_studies(const db::Table& a, const db::Table& b,
                          const std::vector<db::Table>& seeds) {
    const auto sa = summarise(a), sb = summarise(b);
    std::vector<std::map<std::string, std::map<Key, Summary>>> ss;
    for (const db::Table& t : seeds) ss.push_back(summarise(t));
    db::Table out;
    out.columns = {"pressure_mpa", "amplitude",
                   "measure",      "times_a",
                   "times_b",      "median_a",
                   "median_b",     "difference",
                   "relative",     "slope_a",
                   "slope_b",      "slope_diff",
                   "seed_spread",  "diff_over_sqrt2_spread"};
    for (const std::string& m : compared_measures()) {
        if (!sa.count(m) || !sb.count(m)) continue;
        for (const auto& [key, x] : sa.at(m)) {
            const auto it = sb.at(m).find(key);
            if (it == sb.at(m).end()) continue;
            const Summary& y = it->second;
            std::vector<double> medians = {x.median};
            for (const auto& s : ss)
                if (s.count(m) && s.at(m).count(key)) medians.push_back(s.at(m).at(key).median);
            const double spread = seeds.empty() ? NAN : sample_std(medians);
            const double diff = y.median - x.median;
            out.rows.push_back({key.first, key.second, m, static_cast<std::int64_t>(x.times),
                                static_cast<std::int64_t>(y.times), cell(x.median), cell(y.median),
                                cell(diff), cell(x.median != 0 ? diff / std::abs(x.median) : NAN),
                                cell(x.slope), cell(y.slope), cell(y.slope - x.slope), cell(spread),
                                cell(spread > 0 ? diff / (std::sqrt(2.0) * spread) : NAN)});
        }
    }
    if (out.rows.empty())
        throw ConfigError("campaign compare: the two campaigns share no (pressure, amplitude) "
                          "with measured perturbed runs");
    std::sort(out.rows.begin(), out.rows.end(), [](const auto& l, const auto& r) {
        const double lp = number(l[0]), rp = number(r[0]), la = number(l[1]), ra = number(r[1]);
        if (lp != rp) return lp < rp;
        if (la != ra) return la < ra;
        return std::get<std::string>(l[2]) < std::get<std::string>(r[2]);
    });
    return out;
}

}  // namespace gouge::measure
