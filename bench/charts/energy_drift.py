#!/usr/bin/env python3
"""Charts bench_energy_drift's CSV: energy error and cost against dt / sqrt(m/k), blow-ups marked.

usage: bench_energy_drift --csv > drift.csv && python3 bench/charts/energy_drift.py drift.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, out):
    rows = list(csv.DictReader(open(src)))
    fig, (ax, cost) = plt.subplots(1, 2, figsize=(10, 4))
    for name, colour in (("symplectic_euler", "tab:blue"), ("velocity_verlet", "tab:orange")):
        mine = [r for r in rows if r["integrator"] == name]
        ok = [r for r in mine if r["stable"] == "1"]
        bad = [r for r in mine if r["stable"] == "0"]
        x = [float(r["dt_over_sqrt_m_k"]) for r in ok]
        ax.loglog(x, [float(r["max_rel_energy_error"]) for r in ok], "o-", color=colour, label=name)
        cost.loglog([float(r["max_rel_energy_error"]) for r in ok],
                    [float(r["particle_steps_per_s"]) * float(r["dt"]) for r in ok], "o-",
                    color=colour, label=name)
        for r in bad:
            ax.axvline(float(r["dt_over_sqrt_m_k"]), color=colour, ls=":",
                       label=f"{name}: blow-up at {float(r['dt_over_sqrt_m_k']):.2f}")
    ax.axvline(0.27, color="k", ls="--", lw=0.8, label="paper's dt (0.27)")
    ax.set_xlabel("dt / sqrt(m/k) of the smallest particle")
    ax.set_ylabel("max |E - E0| / E0 over 1 t0")
    ax.set_title("Energy error of a frictionless elastic packing")
    ax.legend(fontsize=7)
    cost.set_xlabel("max |E - E0| / E0")
    cost.set_ylabel("cost: t0 x particles per second")
    cost.set_title("Speed against accuracy")
    cost.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
