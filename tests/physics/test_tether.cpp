// Tethered boundary sets (ESyS-Particle's bonded driving plate): the spring law against the
// analytic motion of a dragged oscillator, and the quasi-static servo against a constant force.

#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace gouge;
using namespace gouge::test;

namespace {

const Group hcp_top{Kind::hcp, Block::driver};

// Particles far apart (no contacts), all in one tethered set of stiffness k.
Simulation tethered_row(int count, double k, double dt) {
    Particles p;
    p.resize(count);
    for (Index i = 0; i < count; ++i) {
        p.id[i] = i;
        p.x.col(i) = Vec3(5.0 * i, 10.0, 5.0);
        p.radius[i] = 0.5;
        p.group[i] = hcp_top;
    }
    set_mass_from_density(p, 1.0);
    Simulation s = make_sim(std::move(p), dt);
    BoundarySet plate;
    plate.name = "plate";
    plate.tether = k;
    for (Index i = 0; i < count; ++i) plate.members.push_back(i);
    attach(plate, s.p);
    s.sets = {plate};
    s.observe.stress_set = 0;
    s.observe.area = 1.0;
    s.sample_every = 1;
    return s;
}

}  // namespace

// An anchor pulled at constant speed V from rest drags a mass m on a spring k:
//   x(t) - x0 = V t - (V / omega) sin(omega t),  omega = sqrt(k / m).
TEST(Tether, ADraggedParticleFollowsTheAnalyticOscillation) {
    const double k = 1e4, dt = 1e-5, v0 = 0.3;
    Simulation s = tethered_row(1, k, dt);
    EXPECT_GT(s.p.inv_mass[0], 0.0);     // a member is free ...
    EXPECT_EQ(s.p.inv_inertia[0], 0.0);  // ... and does not rotate
    s.sets[0].axis[0].ramp = VelocityRamp{v0, 0.0, 0.0};
    s.prepare();
    const double omega = std::sqrt(k / s.p.mass[0]);
    const double amplitude = v0 / omega, x0 = s.p.x(0, 0);
    ASSERT_LT(omega * dt, 0.01);
    double worst = 0.0;
    const int steps = static_cast<int>(3 * 2 * std::numbers::pi / omega / dt);
    for (int n = 0; n < steps; ++n) {
        s.advance(1);
        const double t = s.time();
        const double exact = v0 * t - amplitude * std::sin(omega * t);
        const double moved = s.p.x(0, 0) - x0;
        worst = std::max(worst, std::abs(moved - exact));
        if (n % 97 == 0) {
            // The run's last sample is of this state: the set's force is the spring's pull on
            // the anchor, k (x - anchor), the anchor at x0 + V t.
            ASSERT_EQ(s.series.column("time").back(), t);
            EXPECT_NEAR(s.series.column("drive_x").back(), v0 * t, 1e-12);
            EXPECT_NEAR(s.series.column("shear_stress").back(), -k * (moved - v0 * t),
                        1e-9 * k * amplitude);
        }
    }
    EXPECT_LT(worst, 0.01 * amplitude);  // symplectic Euler's phase error at omega dt < 0.01
    EXPECT_EQ(s.p.x(1, 0), 10.0);        // nothing pulls it off its line
}

// The servo of a tethered set places the anchors every step where the springs carry the load:
// a massless plate in balance. With nothing else acting, the members then fall under exactly
// the load, a constant force: y_n = y_0 - (L / M) dt^2 n (n + 1) / 2 for symplectic Euler.
TEST(Tether, AServoPlateCarriesExactlyTheLoadEveryStep) {
    const int count = 3;
    const double k = 1e5, dt = 1e-4, load = 2.0;
    Simulation s = tethered_row(count, k, dt);
    Servo servo;
    servo.load = load;
    servo.push = -1.0;
    s.sets[0].axis[1].servo = servo;
    s.prepare();
    const double total_mass = s.p.mass.sum();
    const int n = 400;
    s.advance(n);
    const auto& sigma = s.series.column("normal_stress");
    ASSERT_EQ(sigma.size(), static_cast<size_t>(n + 1));
    for (double v : sigma)
        ASSERT_NEAR(v, load, 1e-8 * load);  // area 1 (round-off of k times a stretch)
    const double fall = load / total_mass * dt * dt * n * (n + 1) / 2.0;
    for (Index i = 0; i < count; ++i) {
        EXPECT_NEAR(s.p.x(1, i), 10.0 - fall, 1e-8 * fall) << i;
        EXPECT_EQ(s.p.x(0, i), 5.0 * i);
    }
    // The springs are stretched by L / (n k) each, whatever the fall.
    const BoundarySet& plate = s.sets[0];
    EXPECT_NEAR(plate.x0(1, 0) + plate.anchor_offset[1] - s.p.x(1, 0), -load / (count * k), 1e-9);
}

// A tethered plate's stiffness joins the time-step guard: a member's spring is one of its
// contacts.
TEST(Tether, TheTetherStiffnessEntersTheStabilityEstimate) {
    Simulation s = tethered_row(1, 1e12, 1e-5);
    const StabilityEstimate est = s.stability();
    EXPECT_NEAR(est.critical_dt, std::sqrt(s.p.mass[0] / 1e12), 1e-18);
}
