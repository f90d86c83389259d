#include "readings.hpp"

#include <cmath>

namespace gouge::db {

namespace {

Value pressure_value(std::optional<double> pressure) {
    return pressure ? Value(*pressure) : Value(nullptr);
}

// Columns of the perturbed runs (r), their measures (m) and the readings table `x`.
Table perturbed_with(Connection& c, const std::string& columns, const std::string& table,
                     const std::string& order, std::optional<double> pressure) {
    Statement s(c, "SELECT " + columns + " FROM runs r JOIN measures m ON m.run_id = r.id JOIN " +
                       table +
                       " x ON x.run_id = r.id WHERE r.kind = 'perturbed' "
                       "AND (?1 IS NULL OR abs(r.pressure_mpa - ?1) < 1e-9) "
                       "ORDER BY r.pressure_mpa, " +
                       order + ", r.vibration_index, r.amplitude, r.twin");
    s.bind(1, pressure_value(pressure));
    return collect(s);
}

}  // namespace

std::optional<std::array<double, 3>> measure_window(Connection& c, const std::string& run_id) {
    Statement s(c, "SELECT window_begin, window_end, extension_end FROM measures WHERE run_id = ?");
    s.bind(1, run_id);
    if (!s.step()) return std::nullopt;
    return std::array<double, 3>{s.real(0), s.real(1), s.is_null(2) ? NAN : s.real(2)};
}

bool has_readings(Connection& c, const std::string& run_id) {
    Statement s(c, "SELECT (SELECT count(*) FROM mu_readings WHERE run_id = ?1) + "
                   "(SELECT count(*) FROM rs_group_readings WHERE run_id = ?1)");
    s.bind(1, run_id);
    s.step();
    return s.integer(0) > 0;
}

void put_mu_readings(Connection& c, const std::string& run_id, const std::vector<MuReading>& r) {
    Transaction t(c);
    for (const MuReading& m : r) {
        Statement s(c, "INSERT OR REPLACE INTO mu_readings (run_id, phase, reading, t_begin, "
                       "t_end, samples, mean, p5, p95, in_range) "
                       "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
        s.bind_all({run_id, m.phase, m.reading, m.t_begin, m.t_end,
                    static_cast<std::int64_t>(m.samples), finite(m.mean), finite(m.p5),
                    finite(m.p95), finite(m.in_range)})
            .run();
    }
    t.commit();
}

void put_event_readings(Connection& c, const std::string& run_id,
                        const std::vector<GroupExcess>& groups,
                        const std::vector<EnergyReading>& energies) {
    Transaction t(c);
    for (const GroupExcess& g : groups) {
        Statement s(c, "INSERT OR REPLACE INTO rs_group_readings (run_id, contact_group, "
                       "rs_peak, rs_excess_peak) VALUES (?, ?, ?, ?)");
        s.bind_all({run_id, g.group, finite(g.rs_peak), finite(g.rs_excess_peak)}).run();
    }
    for (const EnergyReading& e : energies) {
        Statement s(c, "INSERT OR REPLACE INTO energy_readings (run_id, k_series, background, "
                       "thickness, span, k_background, energy) VALUES (?, ?, ?, ?, ?, ?, ?)");
        s.bind_all({run_id, e.k_series, e.background, e.thickness, e.span, finite(e.k_background),
                    finite(e.energy)})
            .run();
    }
    t.commit();
}

Table query_mu_reading_rows(Connection& c, std::optional<double> pressure) {
    Statement s(
        c, "SELECT r.pressure_mpa, r.velocity, x.phase, x.reading, x.t_begin, x.t_end, x.samples, "
           "x.mean, x.p5, x.p95, x.in_range FROM runs r JOIN mu_readings x "
           "ON x.run_id = r.id WHERE r.kind = 'reference' "
           "AND (?1 IS NULL OR abs(r.pressure_mpa - ?1) < 1e-9) "
           "ORDER BY r.pressure_mpa, r.velocity, x.phase DESC, x.reading");
    s.bind(1, pressure_value(pressure));
    return collect(s);
}

Table query_rs_group_rows(Connection& c, std::optional<double> pressure) {
    return perturbed_with(c,
                          "r.pressure_mpa, r.vibration_index, r.t_prime, r.amplitude, r.twin, "
                          "x.contact_group, x.rs_peak, x.rs_excess_peak",
                          "rs_group_readings", "x.contact_group", pressure);
}

Table query_energy_reading_rows(Connection& c, std::optional<double> pressure) {
    return perturbed_with(c,
                          "r.pressure_mpa, r.vibration_index, r.t_prime, r.amplitude, r.twin, "
                          "m.stress_drop, x.k_series, x.background, x.thickness, x.span, "
                          "x.k_background, x.energy",
                          "energy_readings", "x.k_series, x.background, x.thickness, x.span",
                          pressure);
}

}  // namespace gouge::db
