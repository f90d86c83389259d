#include "integrate/integrator.hpp"

#include "core/thread_share.hpp"

namespace gouge {

std::optional<Integrator> integrator_from_name(std::string_view name) {
    if (name == "symplectic_euler") return Integrator::symplectic_euler;
    if (name == "velocity_verlet") return Integrator::velocity_verlet;
    return std::nullopt;
}

std::string integrator_name(Integrator i) {
    return i == Integrator::symplectic_euler ? "symplectic_euler" : "velocity_verlet";
}

namespace {

void kick(Particles& p, double h) {
    const Index n = p.size();
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        p.v.col(i) += (p.inv_mass[i] * h) * p.f.col(i);
        p.w.col(i) += (p.inv_inertia[i] * h) * p.torque.col(i);
    }
}

// v += F/m h, w += M/I h, then x += v dt.
void kick_drift(Particles& p, double h, double dt) {
    const Index n = p.size();
#pragma omp parallel
    {
        const auto [lo, hi] = static_share(n);
        kick_drift_range(p, lo, hi, h, dt);
    }
}

}  // namespace

void integrate_before_force(Integrator kind, Particles& p, double dt) {
    if (kind == Integrator::velocity_verlet) kick_drift(p, 0.5 * dt, dt);
}

void integrate_after_force(Integrator kind, Particles& p, double dt) {
    if (kind == Integrator::symplectic_euler)
        kick_drift(p, dt, dt);
    else
        kick(p, 0.5 * dt);
}

}  // namespace gouge
