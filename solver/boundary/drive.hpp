#pragma once
// Prescribed motions, each a pure function of absolute time so that a restart or a fork evaluates
// exactly what the uninterrupted run would (never accumulated per-step increments).

#include <cmath>
#include <numbers>

namespace gouge {

// Velocity ramped smoothly from v_initial (0 unless a patch says otherwise) at t_start to v0 at
// t_start + ramp_time, then held:
//   v(t) = v_initial + (v0 - v_initial) (1 - cos(pi s)) / 2,
//   s = (t - t_start) / ramp_time in [0, 1].
// A start from the speed a set already has keeps a set on springs (a tethered plate) from being
// jerked; with v_initial = 0 the arithmetic is that of a ramp from rest, bit for bit.
struct VelocityRamp {
    double v0 = 0.0;
    double t_start = 0.0;
    double ramp_time = 0.0;
    double v_initial = 0.0;

    double velocity(double t) const {
        const double s = t - t_start;
        if (s <= 0.0) return v_initial;
        if (s >= ramp_time) return v0;
        return v_initial +
               0.5 * (v0 - v_initial) * (1.0 - std::cos(std::numbers::pi * s / ramp_time));
    }
    double displacement(double t) const {
        const double s = t - t_start;
        if (s <= 0.0) return v_initial * s;
        if (s >= ramp_time) return v_initial * s + (v0 - v_initial) * (s - 0.5 * ramp_time);
        return v_initial * s +
               0.5 * (v0 - v_initial) *
                   (s - ramp_time / std::numbers::pi * std::sin(std::numbers::pi * s / ramp_time));
    }
};

// The paper's boundary vibration (Ferdowsi et al. 2013, Eqs. 1-2; docs/reference/units.md):
//   u(t) = A f(t) sin(omega (t - t')),  f(t) = [tanh((t - t')/tau) - tanh((t - t' - T)/tau)] / 2,
// omega = 2 pi f0. The paper's Eq. 1 is the per-step increment of this u.
struct Vibration {
    double amplitude = 0.0;   // A, model length units
    double frequency = 1000;  // f0, 1/t0
    double tau = 0.01;        // rise and decay time
    double duration = 0.02;   // T_nu
    double t_prime = 0.0;     // centre of the rising edge

    double envelope(double t) const {
        const double s = t - t_prime;
        return 0.5 * (std::tanh(s / tau) - std::tanh((s - duration) / tau));
    }
    double displacement(double t) const {
        return amplitude * envelope(t) *
               std::sin(2.0 * std::numbers::pi * frequency * (t - t_prime));
    }
    double velocity(double t) const {
        const double s = t - t_prime;
        const double omega = 2.0 * std::numbers::pi * frequency;
        const double c1 = std::cosh(s / tau), c2 = std::cosh((s - duration) / tau);
        const double df = 0.5 / tau * (1.0 / (c1 * c1) - 1.0 / (c2 * c2));
        return amplitude * (df * std::sin(omega * s) + envelope(t) * omega * std::cos(omega * s));
    }
    // The vibration window (f is non-negligible from 4 tau before to T + 4 tau after), where
    // drops and energies are measured. At its edges f = 3.3e-4 (tau = 0.01, T = 0.02); it falls
    // by e^2 per tau beyond them (2e-9 at 10 tau before t', where campaigns fork).
    double window_begin() const { return t_prime - 4.0 * tau; }
    double window_end() const { return t_prime + duration + 4.0 * tau; }
};

}  // namespace gouge
