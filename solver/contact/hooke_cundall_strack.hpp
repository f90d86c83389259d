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

// n: unit normal from i to j; delta: overlap (> 0); v_t: tangential velocity of i's contact
// point relative to j's; kn_scale: stiffness factor of the stiffness convention (1 or (ri+rj)/4).
inline ContactForce evaluate(const HookeCundallStrack& law, const Vec3& n, double delta,
                             const Vec3& v_t, double dt, double k_scale, ShearHistory& h) {
    ContactForce out;
    const double fn = law.kn * k_scale * delta;
    out.normal = -fn * n;
    const double ks = law.ks * k_scale;
    if (ks == 0.0) {
        h = ShearHistory{};
        return out;
    }
    Vec3 s = h.spring;
    const double s2 = s.squaredNorm();
    if (s2 > 0.0) {
        s -= n * n.dot(s);
        const double t2 = s.squaredNorm();
        if (t2 > 0.0) s *= std::sqrt(s2 / t2);
    }
    s += v_t * dt;
    // Compared squared: sticking contacts (most of them) need no square root.
    const double trial2 = ks * ks * s.squaredNorm();
    const double cap = (h.sliding ? law.mu_dynamic : law.mu_static) * fn;
    if (trial2 > cap * cap) {
        const double trial = std::sqrt(trial2);
        const double ft = law.mu_dynamic * fn;
        s *= ft / trial;  // trial > cap >= 0
        h.sliding = true;
    } else {
        h.sliding = false;
    }
    h.spring = s;
    out.tangential = -ks * s;
    return out;
}

}  // namespace gouge
