#pragma once
// Hookean normal spring + Cundall–Strack tangential spring capped by Coulomb friction.
//
//   Fn = max(0, kn * delta + c * v_n)       (delta = ri + rj - d > 0; v_n the approach speed;
//                                            c = 0 unless a restitution e < 1 sets a dashpot)
//   s <- rotate s into the current tangent plane, keeping |s|   (the contact plane turns)
//   s <- s + v_t * dt                       (v_t: tangential relative velocity at the contact)
//   Ft = -ks * s, capped at mu * Fn; mu = mu_static while sticking, mu_dynamic once sliding.
//   At the cap the spring is shortened to |Ft| / ks, so it holds exactly the force it exerts.
//
// Cundall & Strack (1979), Géotechnique 29:47; the paper (Ferdowsi et al. 2013, §2) uses it with
// kn = ks = 5.954e7 and mu = 0.4 (gouge–gouge) or 0.7 (gouge–block). Elastic repulsion between
// unbonded block particles is the member of this family with ks = 0 and mu = 0.

#include "core/types.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gouge {

struct HookeCundallStrack {
    double kn = 0.0;
    double ks = 0.0;
    double mu_static = 0.0;
    double mu_dynamic = 0.0;
    // Normal restitution of a head-on impact (1: no dashpot). A dashpot c = 2 gamma
    // sqrt(m* kn) with gamma = -ln e / sqrt(pi^2 + ln^2 e) gives e for the linear spring; the
    // force is never attractive, so a real impact rebounds a little more (test HeadOn.*Dashpot).
    double restitution = 1.0;
};

// 2 gamma of a restitution e: the dashpot is c = two_gamma(e) sqrt(m* k).
inline double two_gamma(double e) {
    const double l = std::log(e);
    return -2.0 * l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// What a contact remembers between steps. Reset when the contact opens.
struct ShearHistory {
    Vec3 spring = Vec3::Zero();  // incremental shear displacement, in the contact plane
    bool sliding = false;        // at the Coulomb cap at the last evaluation
};

struct ContactForce {
    Vec3 normal = Vec3::Zero();      // normal force on particle i
    Vec3 tangential = Vec3::Zero();  // tangential force on particle i
};

// The law on plain doubles, branch-free, so that the pair loop can evaluate it for many contacts
// at once (SIMD) with exactly the arithmetic of one contact.
//   in:  n (unit normal from i to j), delta (overlap > 0), vt (tangential velocity of i's contact
//        point relative to j's), dt, k_scale (1, or (ri + rj)/4 for radius scaling), f_damp (the
//        dashpot's c v_n; -0.0 without one, so that kn delta + f_damp is kn delta exactly)
//   in/out: the spring s and the sliding flag (1.0 or 0.0)
//   out: fn (normal force magnitude, pushing i away from j along -n) and ft (tangential force
//        on i)
inline void hooke_cundall_strack(double kn, double ks_law, double mu_static, double mu_dynamic,
                                 double nx, double ny, double nz, double delta, double vtx,
                                 double vty, double vtz, double dt, double k_scale, double f_damp,
                                 double& sx, double& sy, double& sz, double& sliding, double& fn,
                                 double& ftx, double& fty, double& ftz) {
    fn = std::max(0.0, kn * k_scale * delta + f_damp);
    const double ks = ks_law * k_scale;
    // Rotate the spring into the current tangent plane, keeping its length.
    const double s2 = sx * sx + sy * sy + sz * sz;
    const double along = nx * sx + ny * sy + nz * sz;
    double px = sx - nx * along, py = sy - ny * along, pz = sz - nz * along;
    const double t2 = px * px + py * py + pz * pz;
    // (Divisions and roots are taken unconditionally and their results selected: no branch, so
    // the SIMD loop can if-convert.)
    const double ratio = s2 / (t2 > 0.0 ? t2 : 1.0);
    const double keep = std::sqrt(t2 > 0.0 ? ratio : 1.0);
    px = px * keep + vtx * dt;
    py = py * keep + vty * dt;
    pz = pz * keep + vtz * dt;
    // Coulomb cap, compared squared: sticking contacts (most of them) need no root.
    const double trial2 = ks * ks * (px * px + py * py + pz * pz);
    const double cap = (sliding != 0.0 ? mu_dynamic : mu_static) * fn;
    const bool slide = trial2 > cap * cap;
    const double root = std::sqrt(trial2);
    const double capped = mu_dynamic * fn / (root > 0.0 ? root : 1.0);
    const double shorten = slide ? capped : 1.0;
    // A law without shear stiffness (elastic repulsion) keeps no spring.
    const double factor = ks == 0.0 ? 0.0 : shorten;
    sx = px * factor;
    sy = py * factor;
    sz = pz * factor;
    sliding = (slide & (ks != 0.0)) ? 1.0 : 0.0;
    ftx = -ks * sx;
    fty = -ks * sy;
    ftz = -ks * sz;
}

// The dashpot's force c v_n for a pair of reduced mass m_star approaching at v_n (-0.0 when the
// law has none).
inline double dashpot_force(double two_gamma_e, double m_star, double kn_scaled, double v_n) {
    return two_gamma_e > 0.0 ? two_gamma_e * std::sqrt(m_star * kn_scaled) * v_n : -0.0;
}

// One contact, on vectors (tests and reference): n unit normal from i to j; delta overlap (> 0);
// v_t tangential velocity of i's contact point relative to j's; k_scale as above; v_n the speed
// at which i approaches j along n and m_star the pair's reduced mass (for a dashpot only).
inline ContactForce evaluate(const HookeCundallStrack& law, const Vec3& n, double delta,
                             const Vec3& v_t, double dt, double k_scale, ShearHistory& h,
                             double v_n = 0.0, double m_star = 0.0) {
    ContactForce out;
    double sliding = h.sliding ? 1.0 : 0.0, fn = 0.0;
    const double f_damp = law.restitution < 1.0 ? dashpot_force(two_gamma(law.restitution), m_star,
                                                                law.kn * k_scale, v_n)
                                                : -0.0;
    hooke_cundall_strack(law.kn, law.ks, law.mu_static, law.mu_dynamic, n[0], n[1], n[2], delta,
                         v_t[0], v_t[1], v_t[2], dt, k_scale, f_damp, h.spring[0], h.spring[1],
                         h.spring[2], sliding, fn, out.tangential[0], out.tangential[1],
                         out.tangential[2]);
    h.sliding = sliding != 0.0;
    out.normal = -fn * n;
    return out;
}

}  // namespace gouge
