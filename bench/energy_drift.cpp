// Accuracy against cost of the integrators: largest relative energy error of a frictionless
// elastic packing over a fixed time, for dt from a quarter of the base step up to where each
// method blows up; and the cost in particle-steps per second. Prints a table (CSV with --csv).
//
// usage: bench_energy_drift [--csv] [--time T]
// The packing is the soft dense lattice of the conservation test (k = 1e5, radii U[0.35, 0.55]),
// whose smallest sqrt(m/k) is 1.34e-3; the base step 1e-4 has the ratio of the paper's 1.5e-5 to
// its 5.5e-5 (0.27) divided by 3.6 — the error is charted against dt / sqrt(m/k), from 0.02 to
// past the blow-up.

#include "core/errors.hpp"
#include "engine/simulation.hpp"
#include "scene/lattice_gas.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

using namespace gouge;

namespace {

Simulation packing(double dt, Integrator integ) {
    LatticeGasSpec spec;
    spec.nx = 12;
    spec.ny = 6;
    spec.nz = 4;
    spec.spacing = 1.0;
    spec.origin_z = 0.55;
    spec.speed = 0.5;
    spec.spin = 1.0;
    spec.seed = 11;
    Simulation s;
    s.p = lattice_gas(spec);
    s.box = Box{true, 12.0};
    s.dt = dt;
    s.integrator = integ;
    const HookeCundallStrack frictionless{1e5, 0, 0, 0};
    for (int a = 0; a < kind_count; ++a)
        for (int b = 0; b < kind_count; ++b)
            s.ff.set_material(static_cast<Kind>(a), static_cast<Kind>(b), frictionless, "elastic");
    s.ff.walls = {ElasticWall{2, 0, 1, 1e5}, ElasticWall{2, 4.1, -1, 1e5},
                  ElasticWall{1, 0, 1, 1e5}, ElasticWall{1, 6, -1, 1e5}};
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    bool csv = false;
    double duration = 1.0;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--csv")
            csv = true;
        else if (arg == "--time" && a + 1 < argc)
            duration = std::stod(argv[++a]);
        else {
            std::fprintf(stderr, "usage: bench_energy_drift [--csv] [--time T]\n");
            return arg == "--help" ? 0 : 2;
        }
    }
    const double t_crit =
        std::sqrt(packing(1e-4, Integrator::velocity_verlet).p.mass.minCoeff() / 1e5);
    if (csv)
        std::printf(
            "integrator,dt,dt_over_sqrt_m_k,max_rel_energy_error,particle_steps_per_s,stable\n");
    else
        std::printf("%-17s %-10s %-10s %-14s %-14s %s\n", "integrator", "dt", "dt/sqrt(m/k)",
                    "max |dE|/E0", "p-steps/s", "stable");
    for (Integrator integ : {Integrator::symplectic_euler, Integrator::velocity_verlet}) {
        // dt / sqrt(m/k): 0.27 is the paper's ratio (1.5e-5 / 5.5e-5).
        for (double f : {0.02, 0.05, 0.1, 0.2, 0.27, 0.35, 0.42, 0.5, 0.6, 0.75}) {
            const double dt = t_crit * f;
            Simulation s = packing(dt, integ);
            s.prepare();
            auto energy = [&] {
                return free_kinetic_energy(s.p) + elastic_energy(s.p, s.ff, s.bonds, s.pairs);
            };
            const double e0 = energy();
            double worst = 0;
            bool stable = true;
            const long steps = std::max(1L, std::lround(duration / dt));
            const auto start = std::chrono::steady_clock::now();
            try {
                for (long k = 0; k < steps; k += 10) {
                    s.advance(std::min(10L, steps - k));
                    worst = std::max(worst, std::abs(energy() - e0) / e0);
                    if (!std::isfinite(worst) || worst > 10) {
                        stable = false;
                        break;
                    }
                }
            } catch (const NumericalError& e) {
                stable = false;
                std::fprintf(stderr, "[info] %s at dt/sqrt(m/k) = %.3g: %s\n",
                             integrator_name(integ).c_str(), dt / t_crit, e.what());
            }
            const double sec =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double rate = static_cast<double>(s.step) * s.p.size() / std::max(sec, 1e-9);
            const std::string name = integrator_name(integ);
            if (csv)
                std::printf("%s,%g,%g,%g,%g,%d\n", name.c_str(), dt, dt / t_crit, worst, rate,
                            stable ? 1 : 0);
            else
                std::printf("%-17s %-10g %-10.3g %-14.3g %-14.3g %s\n", name.c_str(), dt,
                            dt / t_crit, stable ? worst : NAN, rate, stable ? "yes" : "BLOW-UP");
            if (!stable) break;
        }
    }
    return 0;
}
