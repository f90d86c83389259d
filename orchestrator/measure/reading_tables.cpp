#include "measure/reading_tables.hpp"

#include "measure/readings.hpp"
#include "measure/table_values.hpp"
#include "measure/thresholds.hpp"
#include "measure/weakening.hpp"

#include <cmath>
#include <map>

namespace gouge::measure {

db::Table mu_reading_table(const db::Table& rows) {
    db::Table t;
    t.columns = rows.columns;
    t.columns.insert(t.columns.end(), {"supported", "offered"});
    for (auto r : rows.rows) {
        MuReading m{
            text(r[2]),   text(r[3]),   number(r[4]), number(r[5]), static_cast<int>(number(r[6])),
            number(r[7]), number(r[8]), number(r[9]), number(r[10])};  // after pressure, velocity
        const std::int64_t supported = supported_by_definition(m.reading) ? 1 : 0;
        const std::int64_t is_offered = offered(m) ? 1 : 0;
        r.emplace_back(supported);
        if (m.phase == "steady")
            r.emplace_back(is_offered);
        else
            r.emplace_back(nullptr);
        t.rows.push_back(std::move(r));
    }
    return t;
}

db::Table rs_group_table(const db::Table& rows) {
    // (pressure, group) -> {amplitude -> values over the times}, and the twins' values
    std::map<std::pair<double, std::string>, std::map<double, std::vector<double>>> by_amplitude;
    std::map<std::pair<double, std::string>, std::vector<double>> twins;
    for (const auto& r : rows.rows) {
        // pressure_mpa, vibration_index, t_prime, amplitude, twin, contact_group, rs_peak,
        // rs_excess_peak
        const auto key = std::make_pair(number(r[0]), text(r[5]));
        const double amplitude = number(r[3]), excess = number(r[7]);
        const bool is_twin = !is_null(r[4]);
        if (is_twin && std::isfinite(excess))
            twins[key].push_back(excess);
        else if (!is_twin && amplitude > 0)
            by_amplitude[key][amplitude].push_back(excess);
    }
    db::Table t;
    t.columns = {"pressure_mpa",  "contact_group", "amplitude",   "times",
                 "median_excess", "twins",         "noise_floor", "above_floor"};
    for (const auto& [key, amplitudes] : by_amplitude) {
        const auto tw = twins.find(key);
        const std::vector<double> none;
        const std::vector<double>& v = tw == twins.end() ? none : tw->second;
        const double floor = noise_factor * twin_spread(v);
        for (const auto& [a, values] : amplitudes) {
            const double m = median(values);
            t.rows.push_back({key.first, key.second, a, static_cast<std::int64_t>(values.size()),
                              db::finite(m), static_cast<std::int64_t>(v.size()), db::finite(floor),
                              std::isfinite(floor) && std::isfinite(m)
                                  ? db::Value(static_cast<std::int64_t>(m > floor))
                                  : db::Value(nullptr)});
        }
    }
    return t;
}

}  // namespace gouge::measure
