#pragma once
// Time integrators, as two phases around the force evaluation.
//
// symplectic_euler (the paper's, ESyS-Particle's first-order explicit scheme, kick first):
//     after the forces:  v += F/m dt,  w += M/I dt,  x += v dt.
//   Velocities are half-step quantities: v at the end of step n is v(t_n + dt/2). The rotation is
//   the rotational leapfrog of spheres (no orientation is needed, no gyroscopic term).
// velocity_verlet:
//     before the forces: v += F/m dt/2, w += M/I dt/2, x += v dt;
//     after the forces:  v += F/m dt/2, w += M/I dt/2.
// Prescribed particles have inv_mass = inv_inertia = 0 and are then placed by their drive.

#include "core/particles.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace gouge {

enum class Integrator { symplectic_euler, velocity_verlet };

std::optional<Integrator> integrator_from_name(std::string_view name);
std::string integrator_name(Integrator i);

void integrate_before_force(Integrator kind, Particles& p, double dt);
void integrate_after_force(Integrator kind, Particles& p, double dt);

// Particles [lo, hi) of a kick (v += F/m h, w += M/I h) followed by a drift (x += v dt): the
// whole of symplectic Euler's after-force phase, for step loops that fuse it with the force
// gather. One vectorisable loop; each component does exactly the scalar arithmetic.
inline void kick_drift_range(Particles& p, Index lo, Index hi, double h, double dt) {
    double* __restrict x = p.x.data();
    double* __restrict v = p.v.data();
    double* __restrict w = p.w.data();
    const double* __restrict f = p.f.data();
    const double* __restrict t = p.torque.data();
    const double* __restrict inv_mass = p.inv_mass.data();
    const double* __restrict inv_inertia = p.inv_inertia.data();
#pragma omp simd
    for (Index i = lo; i < hi; ++i) {
        const double a = inv_mass[i] * h, b = inv_inertia[i] * h;
        for (int c = 0; c < 3; ++c) {
            v[3 * i + c] += a * f[3 * i + c];
            w[3 * i + c] += b * t[3 * i + c];
            x[3 * i + c] += dt * v[3 * i + c];
        }
    }
}

}  // namespace gouge
