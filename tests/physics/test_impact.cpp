// Analytic binary collisions: head-on (duration, restitution), oblique in gross sliding (Coulomb
// impulse), a bonded pair's oscillation period, a sphere pressed onto a Z wall.

#include "support/systems.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace gouge;
using namespace gouge::test;

namespace {

double gap(const Simulation& s, Index a, Index b) {
    return (s.p.x.col(b) - s.p.x.col(a)).norm() - s.p.radius[a] - s.p.radius[b];
}

struct Impact {
    double duration = 0.0;
    Vec3 v_before_0, v_after_0, v_after_1;
    Vec3 w_after_0;
};

// Steps until the pair has touched and separated again; contact times by linear interpolation
// of the gap between steps.
Impact collide(Simulation& s) {
    s.prepare();
    Impact out;
    out.v_before_0 = s.p.v.col(0);
    double begin = -1, end = -1;
    double g_prev = gap(s, 0, 1);
    for (int k = 0; k < 200000 && end < 0; ++k) {
        const double t_prev = s.time();
        s.advance(1);
        const double g = gap(s, 0, 1);
        const double t = s.time();
        if (begin < 0 && g_prev >= 0 && g < 0)
            begin = t_prev + (t - t_prev) * g_prev / (g_prev - g);
        if (begin >= 0 && g_prev < 0 && g >= 0) end = t_prev + (t - t_prev) * g_prev / (g_prev - g);
        g_prev = g;
    }
    s.advance(10);  // free flight after the contact
    out.duration = end - begin;
    out.v_after_0 = s.p.v.col(0);
    out.v_after_1 = s.p.v.col(1);
    out.w_after_0 = s.p.w.col(0);
    return out;
}

class HeadOn : public ::testing::TestWithParam<Integrator> {};

TEST_P(HeadOn, DurationAndRestitutionMatchTheLinearSpring) {
    const double v = 0.1, r = 0.5;
    Simulation s = make_sim(spheres({{1, Vec3(0, 0, 0), r, Vec3(v, 0, 0)},
                                     {2, Vec3(1.0 + 1e-4, 0, 0), r, Vec3(-v, 0, 0)}}),
                            1e-7);
    s.integrator = GetParam();
    const double m = s.p.mass[0];
    const double m_star = m * m / (m + m);
    const Impact imp = collide(s);
    const double expected = std::numbers::pi * std::sqrt(m_star / paper::k_contact);
    EXPECT_NEAR(imp.duration / expected, 1.0, 0.005) << "duration " << imp.duration;
    const double e = -(imp.v_after_0[0] - imp.v_after_1[0]) / (2 * v);
    EXPECT_NEAR(e, 1.0, 0.001);
    // Momentum of the pair is unchanged.
    EXPECT_NEAR(imp.v_after_0[0] + imp.v_after_1[0], 0.0, 1e-12);
}

// The restitution e that a spring k and a never-attractive dashpot c = 2 gamma sqrt(m* k) give a
// head-on impact: m* x'' = -max(0, k x + c x'), x(0) = 0, x'(0) = 1, integrated by RK4 in tiny
// steps until the force vanishes on the way out; e = -x'(then). (Without the clamp e would be
// exp(-gamma pi / sqrt(1 - gamma^2)): the nominal value.)
double clamped_restitution(double e_nominal) {
    const double m = 1.0, k = 1.0, c = two_gamma(e_nominal) * std::sqrt(m * k);
    auto acc = [&](double x, double v) { return -std::max(0.0, k * x + c * v) / m; };
    double x = 0.0, v = 1.0;
    const double h = 1e-5;
    for (int step = 0; step < 10000000; ++step) {
        const double k1x = v, k1v = acc(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (v < 0 && k * x + c * v <= 0) return -v;
    }
    return NAN;
}

TEST_P(HeadOn, ADashpotGivesTheRestitutionOfTheClampedSpringDashpot) {
    for (const double e_nominal : {0.9, 0.5}) {
        const double v = 0.1, r = 0.5;
        Simulation s = make_sim(spheres({{1, Vec3(0, 0, 0), r, Vec3(v, 0, 0)},
                                         {2, Vec3(1.0 + 1e-4, 0, 0), r, Vec3(-v, 0, 0)}}),
                                1e-7);
        for (auto& m : s.ff.material) m.restitution = e_nominal;
        s.integrator = GetParam();
        const Impact imp = collide(s);
        const double e = -(imp.v_after_0[0] - imp.v_after_1[0]) / (2 * v);
        const double expected = clamped_restitution(e_nominal);
        EXPECT_NEAR(e, expected, 2e-3) << "nominal " << e_nominal;
        EXPECT_GT(expected, e_nominal);  // the clamp: a little more rebound than nominal
        EXPECT_LT(expected, e_nominal + 0.1);
        EXPECT_NEAR(imp.v_after_0[0] + imp.v_after_1[0], 0.0, 1e-12);  // momentum
    }
}

INSTANTIATE_TEST_SUITE_P(Integrators, HeadOn,
                         ::testing::Values(Integrator::symplectic_euler,
                                           Integrator::velocity_verlet));

class ObliqueSliding : public ::testing::TestWithParam<std::tuple<Kind, double>> {};

// A gouge sphere hits a fixed sphere (prescribed, inv_mass 0) with a large tangential velocity so
// that it slides throughout: tangential impulse = mu x normal impulse, J_n = (1 + e) m v_n.
// Gross sliding needs v_t > 7 mu v_n (slip changes by 2 mu v_n from J_t/m and 5 mu v_n from the
// spin); v_t = 10 mu v_n, and v_n small so that the contact normal hardly turns while sliding.
TEST_P(ObliqueSliding, TangentialImpulseIsMuTimesNormalImpulse) {
    const auto [target_kind, mu] = GetParam();
    const double vn = 0.01, vt = 10 * mu * vn, r = 0.45;
    const Block block = target_kind == Kind::gouge ? Block::none : Block::substrate;
    Simulation s = make_sim(spheres({{1, Vec3(0, 0, 0), r, Vec3(vt, vn, 0)},
                                     {2, Vec3(0, 2 * r + 2e-5, 0), r, Vec3::Zero(), Vec3::Zero(),
                                      Group{target_kind, block}}}),
                            1e-7);
    BoundarySet fixed;
    fixed.name = "fixed";
    fixed.members = {1};
    attach(fixed, s.p);
    s.sets.push_back(fixed);
    const double m = s.p.mass[0], inertia = s.p.inertia(0);
    const Impact imp = collide(s);
    const double dvn = imp.v_after_0[1] - vn;
    const double jn = -m * dvn;  // normal impulse on the fixed sphere's side
    EXPECT_NEAR(-dvn / (2 * vn), 1.0, 0.002) << "restitution";
    const double jt = m * (vt - imp.v_after_0[0]);
    EXPECT_NEAR(jt / (mu * jn), 1.0, 0.005) << "Coulomb impulse";
    // Angular impulse: I dw = lever x J_t with lever r (the contact point splits d ~ 2r in the
    // ratio of the radii); friction along -x at the point +r y spins the sphere about +z.
    EXPECT_NEAR(inertia * imp.w_after_0[2] / (r * jt), 1.0, 0.005);
    EXPECT_NEAR(imp.v_after_0[2], 0.0, 1e-15);
}

INSTANTIATE_TEST_SUITE_P(PaperFrictions, ObliqueSliding,
                         ::testing::Values(std::make_tuple(Kind::gouge, paper::mu_gouge),
                                           std::make_tuple(Kind::hcp, paper::mu_block)));

// Two block spheres of radius r on a bond of rest length 2r, stretched by 1e-3, at rest.
Simulation bonded_pair(double r) {
    Simulation s = make_sim(
        spheres({{1, Vec3(0, 0, 0), r, Vec3::Zero(), Vec3::Zero(), {Kind::hcp, Block::substrate}},
                 {2,
                  Vec3(2 * r + 1e-3, 0, 0),
                  r,
                  Vec3::Zero(),
                  Vec3::Zero(),
                  {Kind::hcp, Block::substrate}}}),
        1e-6);
    s.bonds.law.kr = paper::k_bond;
    s.bonds.add(0, 1, 2 * r, 0.0);
    s.bonds.index(2);
    return s;
}

TEST(BondedPair, OscillatesWithPeriodTwoPiSqrtMstarOverKr) {
    const double r = 1.0;
    Simulation s = bonded_pair(r);
    s.prepare();
    const double m_star = s.p.mass[0] / 2;
    const double expected = 2 * std::numbers::pi * std::sqrt(m_star / paper::k_bond);
    std::vector<double> crossings;  // upward zero crossings of the stretch
    double prev = gap(s, 0, 1);
    while (crossings.size() < 6 && s.time() < 20 * expected) {
        const double t0 = s.time();
        s.advance(1);
        const double g = gap(s, 0, 1);
        if (prev < 0 && g >= 0) crossings.push_back(t0 + s.dt * (-prev) / (g - prev));
        prev = g;
    }
    ASSERT_EQ(crossings.size(), 6u);
    const double period = (crossings.back() - crossings.front()) / 5;
    EXPECT_NEAR(period / expected, 1.0, 0.001);
    EXPECT_DOUBLE_EQ(s.p.w.col(0).norm() + s.p.w.col(1).norm(), 0.0);  // blocks never rotate
}

// Cundall's local damping on a bonded pair: a half swing toward the rest length gains
// (1 - alpha) of the spring's energy, the half swing out pays (1 + alpha), so each extreme of the
// stretch is sqrt((1 - alpha) / (1 + alpha)) of the one before.
TEST(BondedPair, LocalDampingShrinksEachSwingBySqrtOfOneMinusOverOnePlusAlpha) {
    const double r = 1.0, alpha = 0.2;
    Simulation s = bonded_pair(r);
    s.ff.local_damping = alpha;
    s.prepare();
    std::vector<double> extremes;  // |stretch| at each turning point
    double prev = gap(s, 0, 1), before = prev;
    while (extremes.size() < 6 && s.step < 2000000) {
        s.advance(1);
        const double g = gap(s, 0, 1);
        if ((prev - before) * (g - prev) < 0) extremes.push_back(std::abs(prev));
        before = prev;
        prev = g;
    }
    ASSERT_EQ(extremes.size(), 6u);
    const double expected = std::sqrt((1 - alpha) / (1 + alpha));
    for (size_t k = 1; k < extremes.size(); ++k)
        EXPECT_NEAR(extremes[k] / extremes[k - 1], expected, 2e-3) << "swing " << k;
}

class PressedOnWall : public ::testing::TestWithParam<StiffnessScaling> {};

// A prescribed sphere pushes a free sphere onto the Z wall; with damping it settles where the
// wall and the pair carry the same force: k_w d_w = k_p d_p, d_w + d_p = D.
TEST_P(PressedOnWall, SettlesAtTheStaticBalanceOfWallAndContact) {
    const double r = 0.5, rk = 0.4, push = 2e-4;
    Simulation s =
        make_sim(spheres({{1, Vec3(0, 0, r), r}, {2, Vec3(0, 0, 2 * r + rk - push), rk}}), 1e-5);
    s.ff.scaling = GetParam();
    s.ff.walls.push_back(ElasticWall{2, 0.0, 1.0, paper::k_contact});
    s.ff.damping = 200.0;
    BoundarySet press;
    press.name = "press";
    press.members = {1};
    attach(press, s.p);
    s.sets.push_back(press);
    s.prepare();
    s.advance(40000);
    const bool radius = GetParam() == StiffnessScaling::radius;
    const double kp = paper::k_contact * (radius ? (r + rk) / 4 : 1.0);
    const double kw = paper::k_contact * (radius ? std::numbers::pi * r : 1.0);
    const double dw = kp * push / (kp + kw);
    EXPECT_NEAR((r - s.p.x(2, 0)) / dw, 1.0, 1e-6);
    EXPECT_NEAR(s.p.f.col(0).norm(), 0.0, 1e-6 * kw * dw);
    EXPECT_NEAR(s.p.f(2, 1) / (kw * dw), 1.0, 1e-6);  // the press carries the wall's force
    EXPECT_NEAR(s.p.x(0, 0), 0.0, 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Conventions, PressedOnWall,
                         ::testing::Values(StiffnessScaling::none, StiffnessScaling::radius));

}  // namespace
