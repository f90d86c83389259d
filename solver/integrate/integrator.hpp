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

// One particle of a kick (v += F/m h, w += M/I h) followed by a drift (x += v dt): the whole of
// symplectic Euler's after-force phase, for step loops that fuse it with the force gather.
inline void kick_drift_particle(Particles& p, Index i, double h, double dt) {
    p.v.col(i) += (p.inv_mass[i] * h) * p.f.col(i);
    p.w.col(i) += (p.inv_inertia[i] * h) * p.torque.col(i);
    p.x.col(i) += dt * p.v.col(i);
}

}  // namespace gouge
