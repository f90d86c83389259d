#include "measure/thresholds.hpp"

#include "measure/weakening.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace gouge::measure {

namespace {

double value_of(const WeakeningRow& r, const std::string& measure) {
    return measure == "friction_deficit" ? r.friction_deficit : r.energy_release;
}

double number(const db::Value& v) {
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* n = std::get_if<std::int64_t>(&v)) return static_cast<double>(*n);
    return NAN;
}

// {amplitude: value} of the runs with A > 0, and the twins' values, of one vibration time.
struct Time {
    double t_prime = NAN;
    std::map<double, double> by_amplitude;
    std::vector<double> twins;
};

std::optional<double> rule(const std::map<double, double>& by_amplitude, double floor) {
    std::vector<double> a, v;
    for (const auto& [amp, x] : by_amplitude) a.push_back(amp), v.push_back(x);
    return threshold_amplitude(a, v, floor);
}

}  // namespace

std::vector<Threshold> thresholds(const std::vector<WeakeningRow>& rows) {
    std::vector<Threshold> out;
    std::map<double, std::map<int, std::vector<const WeakeningRow*>>> by_time;
    for (const WeakeningRow& r : rows) by_time[r.pressure_mpa][r.vibration_index].push_back(&r);
    for (const auto& [p, times] : by_time) {
        for (const std::string measure : {"friction_deficit", "energy_release"}) {
            std::map<double, std::vector<double>> across;  // amplitude -> values over the times
            std::vector<double> floors;
            int fewest = -1;
            for (const auto& [index, runs] : times) {
                Time t;
                for (const WeakeningRow* r : runs) {
                    t.t_prime = r->t_prime;
                    if (r->twin > 0)
                        t.twins.push_back(value_of(*r, measure));
                    else if (r->amplitude > 0)
                        t.by_amplitude[r->amplitude] = value_of(*r, measure);
                }
                const double floor = noise_factor * twin_spread(t.twins);
                const int n = static_cast<int>(t.twins.size());
                out.push_back(
                    {p, index, t.t_prime, measure, n, floor, rule(t.by_amplitude, floor)});
                for (const auto& [a, x] : t.by_amplitude) across[a].push_back(x);
                if (std::isfinite(floor)) floors.push_back(floor);
                fewest = fewest < 0 ? n : std::min(fewest, n);
            }
            std::map<double, double> medians;
            for (const auto& [a, xs] : across) medians[a] = median(xs);
            const double floor = floors.empty() ? NAN : median(floors);
            out.push_back(
                {p, std::nullopt, NAN, measure, std::max(fewest, 0), floor, rule(medians, floor)});
        }
    }
    return out;
}

std::vector<WeakeningRow> weakening_rows(const db::Table& t) {
    std::vector<WeakeningRow> out;
    for (const auto& r : t.rows) {
        WeakeningRow w;
        w.pressure_mpa = number(r[0]);
        w.vibration_index = static_cast<int>(number(r[1]));
        w.t_prime = number(r[2]);
        w.amplitude = number(r[3]);
        w.twin = std::holds_alternative<std::nullptr_t>(r[4]) ? 0 : static_cast<int>(number(r[4]));
        w.friction_deficit = number(r[5]);
        w.energy_release = number(r[6]);
        out.push_back(w);
    }
    return out;
}

db::Table threshold_table(const std::vector<Threshold>& ts) {
    db::Table t;
    t.columns = {"pressure_mpa",
                 "vibration_index",
                 "t_prime",
                 "measure",
                 "twins",
                 "noise_floor",
                 "threshold_amplitude",
                 "paper_no_release_up_to"};
    auto opt = [](const auto& v) { return v ? db::Value(*v) : db::Value(nullptr); };
    for (const Threshold& x : ts) {
        const db::Value paper = std::abs(x.pressure_mpa - 40) < 1e-9  ? db::Value(1e-6)
                                : std::abs(x.pressure_mpa - 4) < 1e-9 ? db::Value(5e-7)
                                                                      : db::Value(nullptr);
        const std::optional<std::int64_t> index =
            x.vibration_index ? std::optional<std::int64_t>(*x.vibration_index) : std::nullopt;
        t.rows.push_back({x.pressure_mpa, opt(index),
                          std::isfinite(x.t_prime) ? db::Value(x.t_prime) : db::Value(nullptr),
                          x.measure, static_cast<std::int64_t>(x.twins),
                          std::isfinite(x.floor) ? db::Value(x.floor) : db::Value(nullptr),
                          opt(x.amplitude), paper});
    }
    return t;
}

}  // namespace gouge::measure
