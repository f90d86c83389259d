// The Hooke + Cundall–Strack kernel on its own: Coulomb cap, static vs dynamic friction, the
// shear spring kept in the tangent plane as the contact turns.

#include "contact/hooke_cundall_strack.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

using namespace gouge;

namespace {

const HookeCundallStrack law{1e4, 1e4, 0.5, 0.3};

TEST(HookeCundallStrack, NormalForceIsRepulsiveAndLinear) {
    ShearHistory h;
    const Vec3 n(1, 0, 0);
    const ContactForce f = evaluate(law, n, 2e-3, Vec3::Zero(), 1e-3, 1.0, h);
    EXPECT_DOUBLE_EQ(f.normal[0], -1e4 * 2e-3);  // pushes i away from j
    EXPECT_EQ(f.tangential.norm(), 0.0);
}

TEST(HookeCundallStrack, ADashpotPushesAgainstTheApproachAndNeverPulls) {
    HookeCundallStrack damped = law;
    damped.restitution = 0.5;
    const double g = two_gamma(0.5);  // 2 gamma = 2 ln 2 / sqrt(pi^2 + ln^2 2)
    EXPECT_NEAR(g, 2 * std::log(2.0) / std::sqrt(M_PI * M_PI + std::log(2.0) * std::log(2.0)),
                1e-15);
    const Vec3 n(1, 0, 0);
    const double delta = 2e-3, m_star = 0.25, c = g * std::sqrt(m_star * 1e4);
    ShearHistory h;
    // Approaching at 0.01: more than the spring; leaving at 0.01: less.
    EXPECT_DOUBLE_EQ(
        -evaluate(damped, n, delta, Vec3::Zero(), 1e-3, 1.0, h, 0.01, m_star).normal[0],
        1e4 * delta + c * 0.01);
    EXPECT_DOUBLE_EQ(
        -evaluate(damped, n, delta, Vec3::Zero(), 1e-3, 1.0, h, -0.01, m_star).normal[0],
        1e4 * delta - c * 0.01);
    // Leaving fast: zero, not attraction.
    EXPECT_EQ(evaluate(damped, n, delta, Vec3::Zero(), 1e-3, 1.0, h, -10.0, m_star).normal[0], 0.0);
    // Restitution 1 is the spring alone, exactly.
    EXPECT_EQ(evaluate(law, n, delta, Vec3::Zero(), 1e-3, 1.0, h, 0.01, m_star).normal[0],
              -1e4 * delta);
}

TEST(HookeCundallStrack, SticksBelowTheStaticCapThenSlidesAtTheDynamicOne) {
    ShearHistory h;
    const Vec3 n(0, 0, 1), vt(1, 0, 0);
    const double delta = 1e-2, dt = 1e-4, fn = 1e4 * delta;  // Fn = 100
    int steps_sticking = 0;
    for (int k = 0; k < 100; ++k) {
        const ContactForce f = evaluate(law, n, delta, vt, dt, 1.0, h);
        if (h.sliding) {
            EXPECT_NEAR(f.tangential.norm(), 0.3 * fn, 1e-12);  // dynamic once sliding
            EXPECT_NEAR(h.spring.norm() * 1e4, 0.3 * fn, 1e-12);
            break;
        }
        ++steps_sticking;
        EXPECT_NEAR(f.tangential[0], -1e4 * dt * (k + 1), 1e-9);  // elastic while sticking
    }
    // Sticking until ks * s exceeds mu_static * Fn = 50: s = 5e-3, 50 steps of 1e-4.
    EXPECT_EQ(steps_sticking, 50);
}

TEST(HookeCundallStrack, ShearSpringStaysInTheTangentPlaneUnderRigidRotation) {
    ShearHistory h;
    Vec3 n(0, 0, 1);
    evaluate(law, n, 1e-2, Vec3(1, 0.5, 0), 1e-4, 1.0, h);  // a spring in the plane z = 0
    const double length = h.spring.norm();
    ASSERT_GT(length, 0);
    // Rotate the pair rigidly about x by 30 degrees in 300 small steps, no relative sliding.
    const Eigen::AngleAxisd step(M_PI / 6 / 300, Vec3::UnitX());
    Vec3 rotated_spring = h.spring;
    for (int k = 0; k < 300; ++k) {
        n = step * n;
        rotated_spring = step * rotated_spring;
        evaluate(law, n, 1e-2, Vec3::Zero(), 1e-4, 1.0, h);
        ASSERT_NEAR(h.spring.dot(n), 0.0, 1e-15);
        ASSERT_NEAR(h.spring.norm(), length, 1e-15);
    }
    // It followed the rotation (to first order in the step angle).
    EXPECT_NEAR((h.spring - rotated_spring).norm() / length, 0.0, 2e-3);
}

TEST(HookeCundallStrack, RepulsionMemberHasNoShear) {
    const HookeCundallStrack repulsion{2e4, 0, 0, 0};
    ShearHistory h;
    const ContactForce f = evaluate(repulsion, Vec3(0, 1, 0), 1e-3, Vec3(3, 0, 0), 1e-3, 1.0, h);
    EXPECT_DOUBLE_EQ(f.normal[1], -20.0);
    EXPECT_EQ(f.tangential.norm(), 0.0);
    EXPECT_EQ(h.spring.norm(), 0.0);
}

}  // namespace
