#pragma once
// Hookean normal spring + Cundall–Strack tangential spring capped by Coulomb friction.
//
//   Fn = kn * delta                         (repulsive only; delta = ri + rj - d > 0)
//   s <- rotate s into the current tangent plane, keeping |s|   (the contact plane turns)
//   s <- s + v_t * dt                       (v_t: tangential relative velocity at the contact)
//   Ft = -ks * s, capped at mu * Fn; mu = mu_static while sticking, mu_dynamic once sliding.
//   At the cap the spring is shortened to |Ft| / ks, so it holds exactly the force it exerts.
//
// Cundall & Strack (1979), Géotechnique 29:47; the paper (Ferdowsi et al. 2013, §2) uses it with
// kn = ks = 5.954e7 and mu = 0.4 (gouge–gouge) or 0.7 (gouge–block). Elastic repulsion between
// unbonded block particles is the member of this family with ks = 0 and mu = 0.

#include "core/types.hpp"

#include <cmath>

namespace gouge {

struct HookeCundallStrack {
    double kn = 0.0;
    double ks = 0.0;
    double mu_static = 0.0;
    double mu_dynamic = 0.0;
};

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
//        point relative to j's), dt, k_scale (1, or (ri + rj)/4 for radius scaling)
//   in/out: the spring s and the sliding flag (1.0 or 0.0)
//   out: fn (normal force magnitude, pushing i away from j along -n) and ft (tangential force
//        on i)
inline void hooke_cundall_strack(double kn, double ks_law, double mu_static, double mu_dynamic,
                                 double nx, double ny, double nz, double delta, double vtx,
                                 double vty, double vtz, double dt, double k_scale, double& sx,
                                 double& sy, double& sz, double& sliding, double& fn, double& ftx,
                                 double& fty, double& ftz) {
    fn = kn * k_scale * delta;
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

// One contact, on vectors (tests and reference): n unit normal from i to j; delta overlap (> 0);
// v_t tangential velocity of i's contact point relative to j's; k_scale as above.
inline ContactForce evaluate(const HookeCundallStrack& law, const Vec3& n, double delta,
                             const Vec3& v_t, double dt, double k_scale, ShearHistory& h) {
    ContactForce out;
    double sliding = h.sliding ? 1.0 : 0.0, fn = 0.0;
    hooke_cundall_strack(law.kn, law.ks, law.mu_static, law.mu_dynamic, n[0], n[1], n[2], delta,
                         v_t[0], v_t[1], v_t[2], dt, k_scale, h.spring[0], h.spring[1], h.spring[2],
                         sliding, fn, out.tangential[0], out.tangential[1], out.tangential[2]);
    h.sliding = sliding != 0.0;
    out.normal = -fn * n;
    return out;
}

}  // namespace gouge
