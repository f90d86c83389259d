// The boundary vibration (docs/reference/units.md), evaluated from absolute time.

#include "boundary/boundary_set.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace gouge;

namespace {

TEST(Vibration, DisplacementIsTheTaperedSineAtEveryStep) {
    Particles p = test::spheres({{1, Vec3(3, -2, 2), 1.0}});
    BoundarySet set;
    set.members = {0};
    attach(set, p);
    Vibration v;
    v.amplitude = 4e-5;
    v.t_prime = 165.8;
    set.axis[1].vibration = v;
    const double dt = 1.5e-5;
    double peak = 0, outside = 0;
    for (std::int64_t step = std::llround(165.6 / dt); step < std::llround(166.0 / dt); ++step) {
        const double t = static_cast<double>(step) * dt;
        place(set, p, t);
        const double s = t - v.t_prime;
        const double f = 0.5 * (std::tanh(s / 0.01) - std::tanh((s - 0.02) / 0.01));
        const double u = 4e-5 * f * std::sin(2 * M_PI * 1000 * s);
        ASSERT_NEAR(p.x(1, 0) - (-2.0), u, 1e-15) << "t = " << t;
        peak = std::max(peak, std::abs(u));
        if (t < v.t_prime - 0.1 || t > v.t_prime + 0.12) outside = std::max(outside, std::abs(u));
    }
    EXPECT_NEAR(peak / 4e-5, std::tanh(1.0), 2e-3);  // f peaks at tanh(1) midway
    EXPECT_LT(outside, 1e-8 * 4e-5);
    EXPECT_NEAR(v.window_begin(), v.t_prime - 0.04, 1e-12);
    EXPECT_NEAR(v.window_end(), v.t_prime + 0.06, 1e-12);
}

TEST(Vibration, VelocityIsTheDerivativeOfTheDisplacement) {
    Vibration v;
    v.amplitude = 1e-5;
    v.t_prime = 2.0;
    for (double t = 1.95; t < 2.07; t += 0.0007) {
        const double h = 1e-7;
        const double numeric = (v.displacement(t + h) - v.displacement(t - h)) / (2 * h);
        EXPECT_NEAR(v.velocity(t), numeric, 1e-6 * 2 * M_PI * 1000 * 1e-5);
    }
}

TEST(VelocityRamp, RampsSmoothlyAndIntegratesExactly) {
    const VelocityRamp r{0.004, 1.0, 2.0};
    EXPECT_EQ(r.velocity(0.5), 0.0);
    EXPECT_NEAR(r.velocity(2.0), 0.002, 1e-15);
    EXPECT_EQ(r.velocity(3.5), 0.004);
    // Displacement = integral of velocity (trapezoid on a fine grid).
    double x = 0, t = 0;
    const double h = 1e-4;
    for (; t < 5.0 - 1e-12; t += h) x += 0.5 * h * (r.velocity(t) + r.velocity(t + h));
    EXPECT_NEAR(r.displacement(5.0), x, 1e-10);
    EXPECT_NEAR(r.displacement(5.0), 0.004 * (4.0 - 1.0), 1e-15);
}

// From a speed to another (how the cross-code check slows a tethered plate from 0.2 to 0.004):
// continuous in speed at both ends, the displacement its integral; from rest, the same bits as
// a ramp that does not name its initial speed.
TEST(VelocityRamp, FromASpeedToAnotherIsContinuousAndIntegratesExactly) {
    const VelocityRamp r{0.004, 1.0, 0.1, 0.2};
    EXPECT_EQ(r.velocity(1.0), 0.2);
    EXPECT_NEAR(r.velocity(1.0 + 1e-9), 0.2, 1e-12);
    EXPECT_NEAR(r.velocity(1.05), 0.102, 1e-15);
    EXPECT_NEAR(r.velocity(1.1 - 1e-9), 0.004, 1e-12);
    EXPECT_EQ(r.velocity(2.0), 0.004);
    double x = 0, t = 1.0;
    const double h = 1e-5;
    for (; t < 2.0 - 1e-12; t += h) x += 0.5 * h * (r.velocity(t) + r.velocity(t + h));
    EXPECT_NEAR(r.displacement(2.0), x, 1e-11);
    EXPECT_NEAR(r.displacement(2.0), 0.2 * 0.05 + 0.004 * 0.05 + 0.004 * 0.9, 1e-15);
    // From rest: the formulas of a ramp from rest, bit for bit (what every run before had).
    const double v0 = 0.004, t0 = 1.0, T = 0.1, pi = std::numbers::pi;
    const VelocityRamp from_rest{v0, t0, T};
    for (double t1 : {1.03, 1.07, 3.0}) {
        const double s1 = t1 - t0;
        const bool held = s1 >= T;
        EXPECT_EQ(from_rest.velocity(t1), held ? v0 : 0.5 * v0 * (1.0 - std::cos(pi * s1 / T)));
        EXPECT_EQ(from_rest.displacement(t1),
                  held ? v0 * (s1 - 0.5 * T) : 0.5 * v0 * (s1 - T / pi * std::sin(pi * s1 / T)));
    }
    EXPECT_EQ(from_rest.velocity(0.5), 0.0);
    EXPECT_EQ(from_rest.displacement(0.5), 0.0);
}

}  // namespace
