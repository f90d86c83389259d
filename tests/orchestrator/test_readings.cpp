// The readings beside the stored measures (measure/readings.hpp, measure/reading_tables.hpp) on
// series whose answers are known: constant forces give known readings of mu; ratios with a known
// bump a known excess per group; constant kinetic energies and a steady drive a known E under
// every choice; a power law a known exponent. And the readings tables round-trip through the
// store.

#include "db/readings.hpp"
#include "db/store.hpp"
#include "measure/measures.hpp"
#include "measure/power_law.hpp"
#include "measure/reading_tables.hpp"
#include "measure/readings.hpp"
#include "observe/observables.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>

using namespace gouge;
using db::MuReading;
namespace fs = std::filesystem;

namespace {

constexpr double dt = 1e-3;

// A series with every observable column, `rows` samples dt apart from t = 0; `fill(row, t)` sets
// the columns by name.
template <class Fill> Series series(int rows, Fill fill) {
    Series s(observable_names());
    for (int k = 0; k < rows; ++k) {
        std::map<std::string, double> row;
        for (const auto& n : s.names) row[n] = 0.0;
        const double t = k * dt;
        row["time"] = t;
        row["step"] = k;
        fill(row, t);
        std::vector<double> values;
        for (const auto& n : s.names) values.push_back(row.at(n));
        s.append(values);
    }
    return s;
}

template <class T>
double column_of(const std::vector<MuReading>& r, const std::string& phase,
                 const std::string& reading, T MuReading::*field) {
    for (const auto& m : r)
        if (m.phase == phase && m.reading == reading) return static_cast<double>(m.*field);
    return NAN;
}

// The shear starts at t = 0.1 (drive_x moves from then on); tau rises linearly to tau_end at
// t = 0.5 and stays; both blocks feel the normal stress 4 and the substrate the same shear stress.
Series loaded(double tau_end) {
    return series(1001, [&](auto& row, double t) {
        row["drive_x"] = std::max(0.0, t - 0.1);
        const double tau = t < 0.5 ? tau_end * t / 0.5 : tau_end;
        row["shear_stress"] = tau;
        row["normal_stress"] = 4.0;
        row["mu"] = tau / 4.0;
        row["substrate_shear_stress"] = tau;
        row["substrate_normal_stress"] = 4.0;
    });
}

TEST(MuReadings, ConstantForcesGiveTheirReadingsAndTheSumOfBothWallsHalvesMu) {
    const auto r = measure::mu_readings(loaded(2.0));
    // steady: the second half of [0.101, 1.0]; tau / sigma = 0.5 there
    EXPECT_NEAR(column_of(r, "steady", "driver", &MuReading::t_begin), 0.5 * (0.101 + 1.0), 1e-12);
    EXPECT_EQ(column_of(r, "steady", "driver", &MuReading::mean), 0.5);
    EXPECT_EQ(column_of(r, "steady", "mean_normal", &MuReading::p95), 0.5);
    EXPECT_EQ(column_of(r, "steady", "substrate", &MuReading::p5), 0.5);
    EXPECT_EQ(column_of(r, "steady", "sum_normal", &MuReading::mean), 0.25);
    EXPECT_EQ(column_of(r, "steady", "sum_normal", &MuReading::in_range), 1.0);
    EXPECT_EQ(column_of(r, "steady", "driver", &MuReading::in_range), 0.0);
    // loading: from the start of shear to the first sample at the peak
    EXPECT_NEAR(column_of(r, "loading", "driver", &MuReading::t_end), 0.5, 1e-12);
    // mu = t there: 400 samples from 0.101 to 0.5, numpy's p5 at position 0.05 x 399; half of
    // them within 0.1..0.3
    EXPECT_EQ(column_of(r, "loading", "driver", &MuReading::samples), 400);
    EXPECT_NEAR(column_of(r, "loading", "driver", &MuReading::p5), 0.101 + 19.95 * dt, 1e-12);
    EXPECT_NEAR(column_of(r, "loading", "driver", &MuReading::in_range), 0.5, 0.005);
    for (const auto& m : r)
        if (m.phase == "steady") {
            EXPECT_FALSE(measure::offered(m)) << m.reading;
        }
}

TEST(MuReadings, OfferedOnlyWhenSupportedAndInsideThePapersRange) {
    const auto r = measure::mu_readings(loaded(1.0));  // steady mu 0.25: driver, mean and substrate
    for (const auto& m : r) {
        if (m.phase != "steady") continue;
        EXPECT_EQ(measure::offered(m), m.reading != "sum_normal") << m.reading;
    }
    EXPECT_FALSE(measure::supported_by_definition("sum_normal"));
    EXPECT_TRUE(measure::supported_by_definition("substrate"));
}

TEST(MuReadings, AFileWithoutTheSubstratesForcesHasNoSamplesOfItsReadings) {
    Series s = loaded(1.0);
    for (double& x :
         s.columns[std::find(s.names.begin(), s.names.end(), "substrate_normal_stress") -
                   s.names.begin()])
        x = NAN;
    const auto r = measure::mu_readings(s);
    EXPECT_EQ(column_of(r, "steady", "substrate", &MuReading::samples), 0);
    EXPECT_TRUE(std::isnan(column_of(r, "steady", "mean_normal", &MuReading::mean)));
    EXPECT_GT(column_of(r, "steady", "driver", &MuReading::samples), 0);
}

// W = [0.2, 0.3], the extension to 0.4.
constexpr double wb = 0.2, we = 0.3, xe = 0.4;

// The control: R = 0.1 per group, K = 2 (bulk 1), drive at speed 0.5, thickness 10 (gouge 4).
Series control_run() {
    return series(501, [](auto& row, double t) {
        for (const char* g :
             {"slip_stick_ratio", "slip_stick_ratio_gouge_gouge", "slip_stick_ratio_gouge_hcp",
              "slip_stick_ratio_gouge_roughness", "slip_stick_ratio_gouge_block"})
            row[g] = 0.1;
        row["kinetic_energy"] = 2.0;
        row["kinetic_energy_bulk"] = 1.0;
        row["drive_x"] = 0.5 * t;
        row["thickness"] = 10.0;
        row["gouge_thickness"] = 4.0;
        row["mu"] = 0.4;
    });
}

TEST(GroupExcess, ABumpInOneGroupIsItsExcessAndTheMixedOneIsTheStoredMeasure) {
    const Series control = control_run();
    Series pert = control;
    const auto col = [&](const std::string& n) -> std::vector<double>& {
        return pert
            .columns[std::find(pert.names.begin(), pert.names.end(), n) - pert.names.begin()];
    };
    col("slip_stick_ratio_gouge_hcp")[250] = 0.4;      // in W: +0.3
    col("slip_stick_ratio_gouge_gouge")[350] = 0.15;   // in the extension: +0.05
    col("slip_stick_ratio_gouge_roughness")[450] = 9;  // after it: not counted
    col("slip_stick_ratio")[260] = 0.3;
    const auto g = measure::group_excess(pert, control, wb, we, xe);
    const auto of = [&](const std::string& name) {
        return *std::find_if(g.begin(), g.end(), [&](const auto& x) { return x.group == name; });
    };
    EXPECT_NEAR(of("gouge_hcp").rs_excess_peak, 0.3, 1e-15);
    EXPECT_EQ(of("gouge_hcp").rs_peak, 0.4);
    EXPECT_NEAR(of("gouge_gouge").rs_excess_peak, 0.05, 1e-15);
    EXPECT_EQ(of("gouge_gouge").rs_peak, 0.1);  // the bump is after W
    EXPECT_EQ(of("gouge_roughness").rs_excess_peak, 0.0);
    const db::Measures m = measure::against_control(pert, control, wb, we, 600, xe, 0.001);
    EXPECT_EQ(of("all").rs_excess_peak, m.rs_excess_peak);
}

// The reference: K = 2 (bulk 1; 3 before t = 0.2) except a slip at t = 0.6, where the rising mu
// drops by 0.11 and K is 100.
Series reference_run() {
    return series(1001, [](auto& row, double t) {
        row["drive_x"] = 0.5 * t;
        const bool slip = t >= 0.6 && t < 0.62;
        row["mu"] = t < 0.6 ? 0.3 + 0.1 * t : 0.25 + 0.1 * (t - 0.6);
        row["kinetic_energy"] = slip ? 100.0 : 2.0 + (t < 0.2 ? 1.0 : 0.0);
        row["kinetic_energy_bulk"] = slip ? 100.0 : 1.0;
    });
}

TEST(EnergyReadings, KnownEnergiesUnderEveryChoiceAndTheStoredOneBitForBit) {
    const Series control = control_run();
    Series pert = control;
    // K_pert = K_control + 1 over W and the extension
    for (size_t k = 0; k < pert.rows(); ++k)
        for (const char* n : {"kinetic_energy", "kinetic_energy_bulk"}) {
            auto& c = pert.columns[std::find(pert.names.begin(), pert.names.end(), n) -
                                   pert.names.begin()];
            c[k] += 1.0;
        }
    const Series ref = reference_run();
    EXPECT_EQ(measure::k_background(ref, "kinetic_energy", 0.5, 1.0), 2.0);  // the slip left out
    EXPECT_EQ(measure::k_background(ref, "kinetic_energy", 0.0, 0.2), 3.0);
    const auto e = measure::energy_readings(pert, control, ref, wb, we, xe);
    ASSERT_EQ(e.size(), 24u);
    // gammadot = 0.5 / thickness; the first sample of W has no term: sum over 0.1 (W) or 0.2
    for (const auto& r : e) {
        const double h = r.thickness == "blocks" ? 10.0 : 4.0;
        const double span = r.span == "W" ? we - wb : xe - wb;
        const double k_pert = r.k_series == "total" ? 3.0 : 2.0;
        // K_0: the control's; the bulk's background 1; the total's 2 in the steady state and 3
        // over the 1 t0 before W
        const double k0 = r.background == "control"  ? k_pert - 1.0
                          : r.k_series == "bulk"     ? 1.0
                          : r.background == "steady" ? 2.0
                                                     : 3.0;
        EXPECT_NEAR(r.energy, (k_pert - k0) * 0.5 / h * span, 1e-9)
            << r.k_series << " " << r.background << " " << r.thickness << " " << r.span;
    }
    const db::Measures m = measure::against_control(pert, control, wb, we, 600, xe, 0.001);
    EXPECT_EQ(e[0].k_series + e[0].background + e[0].thickness + e[0].span, "totalcontrolblocksW");
    EXPECT_EQ(e[0].energy, m.energy_release);
}

TEST(PowerLaw, AnExactLawAndThreePointsWithKnownResiduals) {
    const auto f = measure::power_law_fit({1, 2, 4, 8}, {3, 12, 48, 192});
    EXPECT_EQ(f.n, 4);
    EXPECT_NEAR(f.b, 2.0, 1e-12);
    EXPECT_NEAR(f.a, std::log10(3.0), 1e-12);
    EXPECT_NEAR(f.b_err, 0.0, 1e-12);
    EXPECT_NEAR(f.r2, 1.0, 1e-12);
    // log10 x = 0, 1, 2; log10 y = 0, 2.1, 3.9: b = 1.95, residuals -0.05, 0.1, -0.05
    const auto g = measure::power_law_fit({1, 10, 100, -1, 5},
                                          {1, std::pow(10, 2.1), std::pow(10, 3.9), 4, 0});
    EXPECT_EQ(g.n, 3);  // the pairs with x <= 0 or y <= 0 are left out
    EXPECT_NEAR(g.b, 1.95, 1e-12);
    EXPECT_NEAR(g.b_err, std::sqrt(0.015 / 1.0 / 2.0), 1e-12);
    EXPECT_TRUE(std::isnan(measure::power_law_fit({1}, {1}).b));
}

// Rows as db::query_energy_reading_rows gives them: E = dtau^2 for the events, and two twins of
// E = ±0.5 per time (floor 1.5): the events with E <= 1.5 drop out of "above_floor".
db::Table energy_rows() {
    db::Table t;
    for (int time = 0; time < 2; ++time) {
        for (double a : {1e-6, 2e-6, 4e-6, 8e-6}) {
            const double dtau = a * 1e6;  // 1, 2, 4, 8
            t.rows.push_back({40.0, std::int64_t(time), 1.0 + time, a, nullptr, dtau,
                              std::string("total"), std::string("steady"), std::string("gouge"),
                              std::string("W"), 2.0, dtau * dtau});
        }
        for (int twin : {1, 2})
            t.rows.push_back({40.0, std::int64_t(time), 1.0 + time, 0.0, std::int64_t(twin), 0.0,
                              std::string("total"), std::string("steady"), std::string("gouge"),
                              std::string("W"), 2.0, twin == 1 ? 0.5 : -0.5});
    }
    return t;
}

TEST(EnergyExponents, ThePowerLawsExponentPerSelectionAndTheThresholdAboveTheFloor) {
    const db::Table t = measure::energy_exponent_table(energy_rows());
    const auto col = [&](const std::string& n) {
        return std::find(t.columns.begin(), t.columns.end(), n) - t.columns.begin();
    };
    ASSERT_EQ(t.rows.size(), 4u);  // 40 MPa and all pressures, each all and above_floor
    for (const auto& r : t.rows) {
        const bool above = std::get<std::string>(r[col("selection")]) == "above_floor";
        EXPECT_EQ(std::get<std::int64_t>(r[col("n")]), above ? 6 : 8);  // E = 1 is not above 1.5
        EXPECT_NEAR(std::get<double>(r[col("b")]), 2.0, 1e-12);
    }
    EXPECT_NEAR(std::get<double>(t.rows[0][col("noise_floor")]), 1.5, 1e-12);
    EXPECT_EQ(std::get<double>(t.rows[0][col("threshold_amplitude")]), 2e-6);
    EXPECT_TRUE(std::holds_alternative<std::nullptr_t>(t.rows[2][col("pressure_mpa")]));
}

TEST(RsGroups, TheMedianExcessOverTheTimesAgainstThePooledTwinsFloor) {
    db::Table rows;
    const auto add = [&](int time, double a, db::Value twin, double excess) {
        rows.rows.push_back(
            {4.0, std::int64_t(time), 1.0, a, twin, std::string("gouge_gouge"), 0.0, excess});
    };
    add(0, 1e-6, nullptr, 0.1);
    add(1, 1e-6, nullptr, 0.3);
    add(2, 1e-6, nullptr, 0.2);
    add(0, 0.0, std::int64_t(1), 0.03);
    add(1, 0.0, std::int64_t(1), -0.04);
    add(0, 0.0, nullptr, 0.0);  // the control: in neither
    const db::Table t = measure::rs_group_table(rows);
    ASSERT_EQ(t.rows.size(), 1u);
    EXPECT_EQ(std::get<double>(t.rows[0][4]), 0.2);  // median_excess
    EXPECT_EQ(std::get<std::int64_t>(t.rows[0][5]), 2);
    EXPECT_NEAR(std::get<double>(t.rows[0][6]), 3 * std::sqrt((0.0009 + 0.0016) / 2), 1e-15);
    EXPECT_EQ(std::get<std::int64_t>(t.rows[0][7]), 1);
}

TEST(ReadingsStore, TheReadingsRoundTripAndAreFoundPerRun) {
    const fs::path dir = fs::temp_directory_path() / ("gouge_readings_" + std::to_string(getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "campaign.db").string();
    db::Store store(path);
    EXPECT_EQ(store.schema_version(), 5);
    const int id = store.ensure_campaign("c", "c.json", "h", "{}");
    db::RunRow ref, pert;
    ref.id = "ref";
    ref.kind = "reference";
    pert.id = "pert";
    pert.kind = "perturbed";
    pert.vibration_index = 0;
    pert.t_prime = 1.0;
    pert.amplitude = 1e-6;
    pert.parent = "ref";
    ref.pressure_mpa = pert.pressure_mpa = 40;
    ref.params_json = pert.params_json = "{}";
    store.add_run(id, ref);
    store.add_run(id, pert);
    db::Measures m;
    m.stress_drop = 12;
    store.mark_done("pert", "runs/p.h5", 1, 1, 1, nlohmann::json::object(), m);
    auto& c = store.connection();
    EXPECT_FALSE(db::has_readings(c, "ref"));
    db::put_mu_readings(c, "ref", {{"steady", "driver", 1, 2, 10, 0.45, 0.44, 0.46, 0.0}});
    db::put_event_readings(c, "pert", {{"gouge_hcp", 0.2, NAN}},
                           {{"bulk", "before", "gouge", "W", 0.01, 3e-9}});
    EXPECT_TRUE(db::has_readings(c, "ref"));
    EXPECT_TRUE(db::has_readings(c, "pert"));
    const db::Table mu = measure::mu_reading_table(db::query_mu_reading_rows(c, std::nullopt));
    ASSERT_EQ(mu.rows.size(), 1u);
    EXPECT_EQ(std::get<double>(mu.rows[0][7]), 0.45);
    EXPECT_EQ(std::get<std::int64_t>(mu.rows[0].back()), 0);  // steady, not offered
    const db::Table rs = db::query_rs_group_rows(c, 40.0);
    ASSERT_EQ(rs.rows.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<std::nullptr_t>(rs.rows[0][7]));
    const db::Table e = db::query_energy_reading_rows(c, 40.0);
    ASSERT_EQ(e.rows.size(), 1u);
    EXPECT_EQ(std::get<double>(e.rows[0][5]), 12.0);  // the stored stress drop beside it
    EXPECT_EQ(std::get<double>(e.rows[0][11]), 3e-9);
    EXPECT_EQ(db::measure_window(c, "pert").value()[0], 0.0);
    EXPECT_FALSE(db::measure_window(c, "ref"));
    fs::remove_all(dir);
}

}  // namespace
