// The regime classes of measure/regime_class.hpp on series whose class is known: a sawtooth mu
// with K bursts is stick-slip, a flat noisy mu is steady sliding, slips without K bursts are
// transitional, and two slips in the window (the rate rule's threshold) are borderline.

#include "measure/regime_class.hpp"
#include "measure/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace gouge;
using namespace gouge::measure;

namespace {

constexpr double shear_end = 10.0, distance = 0.04;  // V = 0.004 over 10 t0
constexpr double spacing = 0.003;                    // t0 between samples

// A series over [0, shear_end]: mu a sawtooth rising over `rise` t0 from 0.40 to 0.45 and falling
// back within 0.02 t0 (no teeth: mu flat at 0.45 with noise of +-`noise`); K at 1e-3 with 20 %
// noise, and at each fall `burst` times that (varying by up to a factor 2 between slips).
Series synthetic(double rise, double burst, double noise = 0.0, double first_fall = 0.0) {
    Series s({"time", "mu", "normal_stress", "kinetic_energy", "kinetic_energy_bulk"});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double period = rise + 0.02;
    for (long i = 0; i * spacing <= shear_end + 1e-12; ++i) {
        const double t = i * spacing;
        double mu = 0.45 + noise * u(rng), k = 1e-3 * (1 + 0.2 * u(rng));
        if (rise > 0 && t >= first_fall) {
            const double phase = std::fmod(t - first_fall, period);
            const long tooth = static_cast<long>((t - first_fall) / period);
            mu = phase < rise ? 0.40 + 0.05 * phase / rise : 0.45 - 0.05 * (phase - rise) / 0.02;
            if (phase >= rise) k *= burst * (1.0 + 0.5 * (tooth % 3));
        }
        s.append({t, mu, 600.0 * (1 + 0.001 * u(rng)), k, k});
    }
    return s;
}

TEST(RegimeClass, ASawtoothWithKBurstsIsStickSlip) {
    const RegimeCell c = classify_regime(synthetic(0.28, 1000.0), 0.0, shear_end, distance);
    EXPECT_DOUBLE_EQ(c.window_begin, 5.0);
    EXPECT_DOUBLE_EQ(c.window_distance, 0.02);
    EXPECT_GE(c.slips, 15);
    EXPECT_NEAR(c.slip_rate, c.slips / 0.02, 1e-9);
    EXPECT_NEAR(c.slip_rate_se, std::sqrt(double(c.slips)) / 0.02, 1e-9);
    EXPECT_GT(c.k_jump, 500.0);
    EXPECT_NEAR(c.mu_p95 - c.mu_p5, 0.045, 0.005);
    EXPECT_NEAR(c.sigma_p5, 600.0, 1.0);
    EXPECT_EQ(c.regime, Regime::stick_slip);
    EXPECT_FALSE(c.borderline) << c.borderline_rules.size();
    EXPECT_EQ(regime_name(c.regime), "stick-slip");
}

TEST(RegimeClass, AFlatNoisyMuIsSteadySliding) {
    const RegimeCell c = classify_regime(synthetic(0.0, 1.0, 0.002), 0.0, shear_end, distance);
    EXPECT_EQ(c.slips, 0);
    EXPECT_TRUE(std::isnan(c.k_jump));
    EXPECT_LT(c.mu_p95 - c.mu_p5, mu_spread_threshold);
    EXPECT_EQ(c.slip_rate_se, 1.0 / 0.02);  // never below one slip's counting error
    EXPECT_EQ(c.regime, Regime::steady_sliding);
    // No slip is exactly 2 errors below 2 slips per window: not within them.
    EXPECT_FALSE(c.borderline);
    EXPECT_EQ(regime_name(c.regime), "steady sliding");
}

TEST(RegimeClass, SlipsWithoutKBurstsAreTransitional) {
    const RegimeCell c = classify_regime(synthetic(0.28, 3.0), 0.0, shear_end, distance);
    EXPECT_GE(c.slips, 15);
    EXPECT_LT(c.k_jump, 10.0);
    EXPECT_EQ(c.regime, Regime::transitional);
    EXPECT_FALSE(c.borderline);
}

TEST(RegimeClass, TwoSlipsInTheWindowSitAtTheRateThresholdAndAreBorderline) {
    // Teeth of 2.48 t0 from t = 4.9: falls at 7.36 and 9.84, both in the window [5, 10].
    const RegimeCell c =
        classify_regime(synthetic(2.46, 1000.0, 0.0, 4.9), 0.0, shear_end, distance);
    ASSERT_EQ(c.slips, 2);
    EXPECT_DOUBLE_EQ(c.slip_rate, slips_per_window / c.window_distance);
    EXPECT_TRUE(c.borderline);
    ASSERT_FALSE(c.borderline_rules.empty());
    EXPECT_EQ(c.borderline_rules.front(), "slip_rate");
    EXPECT_EQ(c.regime, Regime::stick_slip);  // on the threshold is on the stick-slip side
}

TEST(RegimeClass, OneSlipIsBorderlineOnTheKJumpItsErrorUnbounded) {
    const RegimeCell c =
        classify_regime(synthetic(4.0, 1000.0, 0.0, 3.5), 0.0, shear_end, distance);
    ASSERT_EQ(c.slips, 1);
    EXPECT_TRUE(std::isinf(c.k_jump_log_se));
    EXPECT_TRUE(c.borderline);
    EXPECT_NE(std::find(c.borderline_rules.begin(), c.borderline_rules.end(), "k_jump"),
              c.borderline_rules.end());
}

TEST(RegimeClass, PercentilesInterpolateAsNumpyAndJumpsAreOverTheMedianOutsideSlips) {
    EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 5), 1.15);
    EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 50), 2.5);
    EXPECT_TRUE(std::isnan(percentile({}, 50)));
    // K = 1 everywhere but 10 inside a slip at [1, 1.02] and 3 just after (background window).
    std::vector<double> t, k;
    for (int i = 0; i <= 300; ++i) {
        t.push_back(i * 0.01);
        k.push_back(t.back() >= 1.0 && t.back() <= 1.03 ? 10.0 : t.back() < 1.3 ? 3.0 : 1.0);
    }
    const auto jumps = k_jumps(t, k, {{1.0, 1.02}});
    ASSERT_EQ(jumps.size(), 1u);
    // Outside [0.95, 1.32]: before 0.95 K = 3 (96 samples), after 1.32 K = 1 (168): median 1.
    EXPECT_DOUBLE_EQ(jumps[0], 10.0);
}

}  // namespace
