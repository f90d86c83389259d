#pragma once
// The readings tables (schema 5, db/migrations/0005_readings.sql; definitions in
// docs/reference/database.md, "Readings"): the rows orchestrator/measure/readings.hpp computes,
// written and read here.

#include "sqlite.hpp"
#include "store.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace gouge::db {

struct MuReading {
    std::string phase;    // loading | steady
    std::string reading;  // driver | mean_normal | sum_normal | substrate
    double t_begin = 0, t_end = 0;
    int samples = 0;  // the finite ones in [t_begin, t_end]
    double mean = 0, p5 = 0, p95 = 0;
    double in_range = 0;  // fraction of the samples in [0.1, 0.3]
};

struct GroupExcess {
    std::string group;          // all | gouge_gouge | gouge_hcp | gouge_roughness | gouge_block
    double rs_peak = 0;         // max over W of the perturbed run's ratio (NaN: none finite)
    double rs_excess_peak = 0;  // max over W + extension of R_pert - R_control (NaN: none)
};

struct EnergyReading {
    std::string k_series;     // total | bulk
    std::string background;   // control | steady | before
    std::string thickness;    // blocks | gouge
    std::string span;         // W | W+extension
    double k_background = 0;  // K_0 (NaN for the control)
    double energy = 0;
};

// A measured run's W and the end of its extension (NaN: none): window_begin, window_end,
// extension_end of measures; none if the run has no measures row.
std::optional<std::array<double, 3>> measure_window(Connection& c, const std::string& run_id);

// Whether the run has rows in mu_readings (reference) or rs_group_readings (perturbed).
bool has_readings(Connection& c, const std::string& run_id);
void put_mu_readings(Connection& c, const std::string& run_id, const std::vector<MuReading>& r);
// Both tables of a perturbed run, in one transaction.
void put_event_readings(Connection& c, const std::string& run_id,
                        const std::vector<GroupExcess>& groups,
                        const std::vector<EnergyReading>& energies);

// Per reference run and reading: pressure_mpa, phase, reading, t_begin, t_end, samples, mean, p5,
// p95, in_range.
Table query_mu_reading_rows(Connection& c, std::optional<double> pressure);
// Per perturbed run and group: pressure_mpa, vibration_index, t_prime, amplitude, twin,
// contact_group, rs_peak, rs_excess_peak.
Table query_rs_group_rows(Connection& c, std::optional<double> pressure);
// Per perturbed run and choice: pressure_mpa, vibration_index, t_prime, amplitude, twin,
// stress_drop (of measures), k_series, background, thickness, span, k_background, energy.
Table query_energy_reading_rows(Connection& c, std::optional<double> pressure);

}  // namespace gouge::db
