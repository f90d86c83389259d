// The measures of weakening (docs/reference/database.md) on synthetic series sampled at the
// solver's dt: the perturbed run's μ is the control's minus a reversible response to the vibration,
// built from the solver's own drive u(t) = A f(t) sin(ω(t − t′)) (boundary/drive.hpp): a term at
// f0, one at 2 f0 and a mean shift ∝ A² f(t)². Optionally a step (weakening that stays). Twins
// differ from the control by a slow drift (two chaotic runs drifting apart).

#include "boundary/drive.hpp"
#include "core/errors.hpp"
#include "measure/compare.hpp"
#include "measure/measures.hpp"
#include "measure/slips.hpp"
#include "measure/thresholds.hpp"
#include "measure/weakening.hpp"
#include "observe/series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace gouge;

namespace {

constexpr double dt = 1.5e-5, t_prime = 1.0, f0 = 1000.0, extension = 0.1;
constexpr double wb = t_prime - 0.04, we = t_prime + 0.06, xe = we + extension;
const std::vector<double> amplitudes = {1e-7, 1e-6, 5e-6, 1e-5, 2e-5, 4e-5};

// Per L0 of amplitude (f0 and 2 f0 terms; drop/A of the quick study is 1500-2300) and per L0².
constexpr double g1 = 2000, g2 = 500, g3 = 3e6;

double mu_control(double t) {
    return 0.3 + 0.004 * std::sin(2 * std::numbers::pi * 3 * t) + 0.01 * (t - 0.9);
}

struct Synthetic {
    double amplitude = 0;
    double step = 0;   // persistent weakening after t_step
    double drift = 0;  // twin: mu drifts by this much per t0 after the fork
    double t_step = t_prime + 0.01;
    double k_step = 0;  // kinetic energy added after t_step
};

// Sparse samples from the fork to W, then every step to the end of the extension, as a run has.
Series make(const Synthetic& s) {
    Series out(
        {"time", "step", "mu", "kinetic_energy", "slip_stick_ratio", "drive_x", "thickness"});
    Vibration v1{s.amplitude, f0, 0.01, 0.02, t_prime};
    Vibration v2{s.amplitude, 2 * f0, 0.01, 0.02, t_prime};
    const auto first = std::llround((t_prime - 0.1) / dt), last = std::llround(xe / dt);
    for (auto n = first; n <= last; ++n) {
        const double t = static_cast<double>(n) * dt;
        if (t < wb - 1e-12 && n % 100 != 0) continue;
        const double f = v1.envelope(t);
        const double after = t >= s.t_step ? 1.0 : 0.0;
        const double deficit = g1 * v1.displacement(t) + g2 * v2.displacement(t) +
                               g3 * s.amplitude * s.amplitude * f * f + s.step * after -
                               s.drift * (t - (t_prime - 0.1));
        const double k = 1e-3 + 50 * s.amplitude * s.amplitude * f * f + s.k_step * after;
        const double rs = 0.05 + 100 * s.amplitude * f + 0.5 * s.step * after;
        out.append({t, static_cast<double>(n), mu_control(t) - deficit, k, rs, 0.004 * t, 5.0});
    }
    return out;
}

db::Measures measure_of(const Synthetic& s) {
    return measure::against_control(make(s), make(Synthetic{}), wb, we, 40 * 150.0, xe, 1.0 / f0);
}

TEST(Weakening, TheReversibleResponseToTheVibrationIsNoWeakening) {
    const std::vector<double> twins = {measure_of({0, 0, 2e-5}).friction_deficit,
                                       measure_of({0, 0, -3e-5}).friction_deficit};
    const double floor = measure::noise_factor * measure::twin_spread(twins);
    std::vector<double> deficits;
    for (double a : amplitudes) {
        const db::Measures m = measure_of({a});
        const double shift = g3 * a * a * std::pow(std::tanh(1.0), 2);  // the A² mean shift at peak
        EXPECT_GT(m.friction_drop, 1400 * a) << a;
        // Stated tolerance: the persistent deficit is below 1e-5 of the raw drop.
        EXPECT_LT(std::abs(m.friction_deficit), 1e-5 * m.friction_drop) << a;
        EXPECT_LT(std::abs(m.energy_release_after), 1e-12) << a;
        EXPECT_LT(std::abs(m.rs_excess_end), 1e-3 * m.rs_excess_peak) << a;
        EXPECT_NEAR(m.rs_excess_peak, 100 * a * std::tanh(1.0), 2 * a) << a;
        // The cycle average keeps the mean shift and 1.5 % of the oscillation at most.
        EXPECT_GT(m.friction_drop_cycle, 0.9 * shift) << a;
        EXPECT_LT(m.friction_drop_cycle, 0.015 * m.friction_drop + 1.05 * shift) << a;
        deficits.push_back(m.friction_deficit);
    }
    EXPECT_GT(floor, 1e-6);
    EXPECT_FALSE(measure::threshold_amplitude(amplitudes, deficits, floor)) << floor;
}

TEST(Weakening, AStepThatStaysIsFoundAtItsAmplitude) {
    const double step = 1e-3;
    const std::vector<double> twins = {measure_of({0, 0, 2e-5}).friction_deficit,
                                       measure_of({0, 0, -3e-5}).friction_deficit};
    const double floor = measure::noise_factor * measure::twin_spread(twins);
    std::vector<double> deficits, energies;
    for (double a : amplitudes) {
        const bool weakens = a >= 1e-5;
        Synthetic s{a, weakens ? step : 0.0};
        s.k_step = weakens ? 1e-3 : 0.0;
        const db::Measures m = measure_of(s);
        deficits.push_back(m.friction_deficit);
        energies.push_back(m.energy_release_after);
        if (weakens) {
            EXPECT_NEAR(m.friction_deficit, step, 0.01 * step) << a;
            EXPECT_NEAR(m.rs_excess_end, 0.5 * step, 0.01 * step) << a;
            // sum of dK gammadot dt over the extension: 1e-3 x (0.004 / 5) x 0.1
            EXPECT_NEAR(m.energy_release_after, 1e-3 * 0.004 / 5 * extension, 1e-10) << a;
        } else {
            EXPECT_LT(std::abs(m.friction_deficit), 1e-6) << a;
        }
    }
    EXPECT_LT(floor, 0.1 * step);
    EXPECT_EQ(measure::threshold_amplitude(amplitudes, deficits, floor), 1e-5);
    EXPECT_EQ(measure::threshold_amplitude(amplitudes, energies, 1e-12), 1e-5);
}

TEST(Weakening, DropOverAmplitudeIsConstantForTheRawDropOnly) {
    std::vector<double> raw, cycle;
    for (double a : amplitudes) {
        const db::Measures m = measure_of({a});
        raw.push_back(m.friction_drop / a);
        cycle.push_back(m.friction_drop_cycle / a);
    }
    const auto [rlo, rhi] = std::minmax_element(raw.begin(), raw.end());
    const auto [clo, chi] = std::minmax_element(cycle.begin(), cycle.end());
    EXPECT_LT(*rhi / *rlo, 1.06) << "raw drop/A " << *rlo << " to " << *rhi;
    EXPECT_GT(*chi / *clo, 3.0) << "cycle-averaged drop/A " << *clo << " to " << *chi;
}

TEST(Weakening, TheExistingMeasuresAreTakenOverWOnly) {
    // A step after W changes nothing measured over W.
    Synthetic late{1e-5, 1e-2};
    late.t_step = we + 0.02;
    late.k_step = 1.0;
    const db::Measures a = measure_of({1e-5}), b = measure_of(late);
    EXPECT_EQ(a.friction_drop, b.friction_drop);
    EXPECT_EQ(a.friction_drop_start, b.friction_drop_start);
    EXPECT_EQ(a.energy_release, b.energy_release);
    EXPECT_EQ(a.rs_final, b.rs_final);
    EXPECT_GT(b.friction_deficit, 0.5e-2);
}

TEST(Weakening, CycleAverageOfASampledSineIsZeroAndMeansAreExact) {
    std::vector<double> t, d, lin;
    for (int n = 0; n <= 4000; ++n) {
        t.push_back(n * dt);
        d.push_back(std::sin(2 * std::numbers::pi * f0 * n * dt + 0.3));
        lin.push_back(2.0 + 3.0 * n * dt);
    }
    EXPECT_LT(std::abs(measure::max_moving_mean(t, d, 3 / f0, 0, 1)), 1e-12);
    // Windows must lie inside the samples: centres too near an end are skipped.
    EXPECT_TRUE(std::isnan(measure::max_moving_mean(t, d, 3 / f0, 0, 0.001)));
    EXPECT_NEAR(measure::interval_mean(t, lin, 0.01, 0.05), 2.0 + 3.0 * 0.03, 1e-13);
    EXPECT_NEAR(measure::interval_mean(t, lin, 0.0123456, 0.0234567),
                2.0 + 1.5 * (0.0123456 + 0.0234567), 1e-13);              // ends between samples
    EXPECT_TRUE(std::isnan(measure::interval_mean(t, lin, 0.05, 0.07)));  // beyond the samples
}

TEST(Threshold, TheNextAmplitudesUpMustStayAboveTheFloor) {
    const std::vector<double> a = {1, 2, 3, 4, 5};
    EXPECT_EQ(measure::threshold_amplitude(a, {0, 5, 0, 5, 5}, 1), 4.0);  // 2 is a fluke
    EXPECT_EQ(measure::threshold_amplitude(a, {2, 2, 2, 2, 2}, 1), 1.0);
    EXPECT_FALSE(measure::threshold_amplitude(a, {5, 5, 5, 5, 0}, 1));
    EXPECT_FALSE(measure::threshold_amplitude(a, {5, 5, 5, 5, NAN}, 1));
    EXPECT_FALSE(measure::threshold_amplitude(a, {5, 5, 5, 5, 5}, NAN));  // no twins, no floor
    EXPECT_DOUBLE_EQ(measure::twin_spread({3, -4}), std::sqrt(12.5));
    EXPECT_TRUE(std::isnan(measure::twin_spread({})));
    EXPECT_EQ(measure::median({3, NAN, 1, 2, INFINITY}), 2.0);  // NULL measures are left out
    EXPECT_TRUE(std::isnan(measure::median({NAN})));
}

TEST(Threshold, PerTimeAndOverTheMedianOfTheTimes) {
    // 3 vibration times, 2 twins each (spread 1e-5, 2e-5, 3e-5: floors 3e-5, 6e-5, 9e-5).
    std::vector<measure::WeakeningRow> rows;
    const std::vector<std::vector<double>> deficit = {
        {1e-6, 5e-5, 1e-4, 2e-4}, {1e-6, 1e-6, 1e-4, 2e-4}, {1e-6, 1e-6, 1e-6, 2e-4}};
    for (int i = 0; i < 3; ++i) {
        const double s = 1e-5 * (i + 1);
        rows.push_back({40, i, 2.0 + i, 0, 0, 0, 0});  // the control
        rows.push_back({40, i, 2.0 + i, 0, 1, s, 0});
        rows.push_back({40, i, 2.0 + i, 0, 2, -s, 0});
        for (int k = 0; k < 4; ++k)
            rows.push_back({40, i, 2.0 + i, amplitudes[k + 1], 0, deficit[i][k], 1.0});
    }
    const auto ts = measure::thresholds(rows);
    ASSERT_EQ(ts.size(), 8u);  // (3 times + median) x 2 measures
    std::vector<std::optional<double>> got;
    for (const auto& t : ts)
        if (t.measure == "friction_deficit") got.push_back(t.amplitude);
    EXPECT_EQ(got, (std::vector<std::optional<double>>{5e-6, 1e-5, 2e-5, 1e-5}));
    EXPECT_NEAR(ts[0].floor, 3e-5, 1e-17);
    EXPECT_EQ(ts[0].twins, 2);
    EXPECT_NEAR(ts[3].floor, 6e-5, 1e-17);  // the median of the floors
    EXPECT_FALSE(ts[3].vibration_index);
    // E of every amplitude is 1 against twins at 0: the smallest amplitude everywhere.
    for (const auto& t : ts)
        if (t.measure == "energy_release") {
            EXPECT_EQ(t.amplitude, 1e-6);
        }
}

}  // namespace

namespace {
// A drop table as db::query_friction_drops gives it: two pressures, `times` vibration times at
// shear stresses 100 + 10 k, amplitudes 1e-6 and 1e-5 (and the control with a twin, left out),
// every measure = base + gain * amplitude * stress.
[[gnu::noinline]] db::Table drop_table(double base, double gain, int times = 3) {
    db::Table t;
    t.columns = {"pressure_mpa", "vibration_index", "shear_stress", "amplitude", "twin"};
    for (const std::string& m : measure::compared_measures()) t.columns.push_back(m);
    for (double p : {4.0, 40.0})
        for (int k = 0; k < times; ++k)
            for (double a : {0.0, 0.0, 1e-6, 1e-5}) {
                const bool twin = a == 0.0 && t.rows.size() % 4 == 1;
                const double stress = 100.0 + 10.0 * k;
                std::vector<db::Value> row;
                row.reserve(5 + measure::compared_measures().size());
                row.emplace_back(p);
                row.emplace_back(static_cast<std::int64_t>(k));
                row.emplace_back(stress);
                row.emplace_back(a);
                if (twin)
                    row.emplace_back(std::int64_t{1});
                else
                    row.emplace_back(nullptr);
                for (size_t m = 0; m < measure::compared_measures().size(); ++m)
                    row.emplace_back(base + gain * a * stress);
                t.rows.push_back(row);
            }
    return t;
}

double column(const db::Table& t, size_t row, const std::string& name) {
    const size_t c = std::find(t.columns.begin(), t.columns.end(), name) - t.columns.begin();
    const db::Value& v = t.rows.at(row).at(c);
    return std::holds_alternative<double>(v) ? std::get<double>(v) : NAN;
}
}  // namespace

TEST(Compare, TheSameStudyGivesZeroDifferencesAndTheSlopeAgainstTheStress) {
    const db::Table a = drop_table(1e-3, 2.0);
    const db::Table out = measure::compare_studies(a, a, {});
    // 2 pressures x 2 amplitudes (the control and twins left out) x every measure
    ASSERT_EQ(out.rows.size(), 4 * measure::compared_measures().size());
    for (size_t r = 0; r < out.rows.size(); ++r) {
        EXPECT_EQ(column(out, r, "difference"), 0.0);
        EXPECT_EQ(column(out, r, "slope_diff"), 0.0);
        const double amp = column(out, r, "amplitude");
        EXPECT_NEAR(column(out, r, "slope_a"), 2.0 * amp, 1e-12 * amp);  // d/d(stress)
        EXPECT_NEAR(column(out, r, "median_a"), 1e-3 + 2.0 * amp * 110.0, 1e-15);
        EXPECT_TRUE(std::isnan(column(out, r, "seed_spread")));
    }
}

TEST(Compare, DifferencesAgainstTheSpreadOfTheSeeds) {
    const db::Table a = drop_table(1e-3, 2.0), b = drop_table(1.5e-3, 2.0);
    // seeds: medians 1e-3 (A itself) and 1.2e-3 -> spread 1.414e-4 (sample std)
    const db::Table out = measure::compare_studies(a, b, {drop_table(1.2e-3, 2.0)});
    for (size_t r = 0; r < out.rows.size(); ++r) {
        EXPECT_NEAR(column(out, r, "difference"), 5e-4, 1e-15);
        const double spread = column(out, r, "seed_spread");
        EXPECT_NEAR(spread, 2e-4 / std::sqrt(2.0), 1e-15);
        EXPECT_NEAR(column(out, r, "diff_over_sqrt2_spread"), 5e-4 / (std::sqrt(2.0) * spread),
                    1e-9);
    }
}

TEST(Compare, StudiesWithNoPressureAndAmplitudeInCommonAreRefused) {
    db::Table a = drop_table(1e-3, 2.0), b = drop_table(1e-3, 2.0);
    for (auto& row : b.rows) row[0] = 10.0;  // another pressure
    EXPECT_THROW(measure::compare_studies(a, b, {}), ConfigError);
}

// The one slip definition (docs/regimes.md): a drop of mu > 0.01 within 0.05 t0, from the
// largest mu just before it to where mu stops falling; slips < 0.1 t0 apart are one.
TEST(Slips, ASawtoothSlipsAtItsPeaksAndAWiggleBelowTheDropDoesNot) {
    std::vector<double> t, mu, wiggle;
    for (int k = 0; k <= 3000; ++k) {  // 3 t0 sampled every 1e-3 t0
        const double tk = k * 1e-3, phase = std::fmod(tk, 1.0);
        t.push_back(tk);
        // stick: rises 0.40 -> 0.46 over 0.98 t0, then falls 0.06 in 0.02 t0
        mu.push_back(phase < 0.98 ? 0.40 + 0.06 * phase / 0.98
                                  : 0.46 - 0.06 * (phase - 0.98) / 0.02);
        wiggle.push_back(0.43 + 0.004 * std::sin(2 * std::numbers::pi * 50 * tk));
    }
    const auto events = measure::slips(t, mu);
    ASSERT_EQ(events.size(), 3u);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(events[k].first, k + 0.98, 1.5e-3) << k;  // starts at the peak
        EXPECT_NEAR(events[k].second, k + 1.0, 1.5e-3) << k;  // ends at the bottom
    }
    EXPECT_TRUE(measure::slips(t, wiggle).empty());  // swings of 0.008 are no slip

    // Dense in one part, sparse in another: the windows are in time, the onsets the same.
    std::vector<double> ts, mus;
    for (size_t k = 0; k < t.size(); ++k)
        if (t[k] < 1.5 || k % 10 == 0) ts.push_back(t[k]), mus.push_back(mu[k]);
    const auto sparse = measure::slips(ts, mus);
    ASSERT_EQ(sparse.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sparse[k].first, events[k].first, 1.1e-2) << k;

    Series s({"time", "mu"});
    for (size_t k = 0; k < t.size(); ++k) s.append({t[k], mu[k]});
    EXPECT_NEAR(measure::next_slip(s, 1.2), 1.98, 1.5e-3);
    EXPECT_TRUE(std::isnan(measure::next_slip(s, 2.99)));
}
