// The boundary vibration of SPEC §5, evaluated from absolute time.

#include "boundary/boundary_set.hpp"
#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
