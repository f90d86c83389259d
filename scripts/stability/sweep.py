#!/usr/bin/env python3
"""Where each integrator fails: the paper scene run at time steps from the paper's up to past the
single-contact estimate sqrt(m/k), with symplectic Euler and velocity Verlet (docs/results/fidelity.md, Stability).

Each trial is what a user running that step would do: CONSOLIDATION t0 of the campaign's
consolidation at 40 MPa (its servos and damping 100; campaigns/paper.json; a fixed length, where
the campaign settles by a rule) and then SHEAR t0 at V = 0.004 without damping (the reference
shear's drive), both at the trial's dt and integrator, past the time-step guard (--force). A trial fails when dem stops on a blow-up (a particle not finite or at the speed
limit) or when the shear's median kinetic energy exceeds GROWTH x that of the paper's step with
the same integrator (energy made by the integrator). Steps are given as multiples f of the
scene's single-contact estimate (dem's "critical", the smallest sqrt(m/k)); the paper's 1.5e-5 is
f = 0.34. Each integrator stops climbing after two failures in a row.

Every trial is a stage file in OUT, so a cut sweep continues. Writes OUT/stability.json,
stability.md and fig_stability.png/.svg. Exit 0 when the sweep ran (failures are results), 1 when
a trial could not be judged, 2 on bad input.
"""
import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts", "regimes"))
import choices  # noqa: E402  the campaign's consolidation and shear, as the table of choices runs them
from cli import BadInput, guarded  # noqa: E402

PAPER_DT = 1.5e-5
INTEGRATORS = ("symplectic_euler", "velocity_verlet")
FACTORS = (0.5, 0.7, 0.9, 1.0, 1.1, 1.2, 1.3, 1.5)
GROWTH = 10.0
GUARD = 0.75  # dem's default dt_safety (solver/io/scene_loader.hpp, default_dt_safety)
SCALES = {"paper": "campaigns/paper.json", "smoke": "campaigns/smoke.json"}


class Sweep:
    def __init__(self, a):
        self.a, self.out = a, os.path.abspath(a.out)
        campaign_file = os.path.join(ROOT, SCALES[a.scale])
        campaign = choices.load_json(campaign_file)
        self.base = choices.load_json(os.path.join(os.path.dirname(campaign_file),
                                                   campaign["scene"]))
        self.consolidate = dict(campaign["consolidation"], at_limit="accept_stress")
        os.makedirs(self.out, exist_ok=True)

    def dem(self, args, out, log):
        """(exit code, last line of the log); a finished stage (its file exists) is 0."""
        if os.path.isfile(out):
            return 0, ""
        cmd = [self.a.dem, "run"] + args + ["--out", out, "--threads", "1", "--force"]
        with open(log, "w") as f:
            f.write(" ".join(cmd) + "\n")
            f.flush()
            rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
        lines = [x for x in open(log).read().splitlines() if x.strip()]
        return rc, lines[-1] if lines else ""

    def critical(self):
        """dem's single-contact sqrt(m/k) and its spin-and-coordination estimate for this scene
        (a zero-step run prints both)."""
        path = os.path.join(self.out, "estimate.json")
        with open(path, "w") as f:
            json.dump(self.base, f)
        log = os.path.join(self.out, "estimate.log")
        rc, _ = self.dem([path, "--steps", "0"], os.path.join(self.out, "estimate.h5"), log)
        text = open(log).read()
        m = re.search(r"\(critical ([0-9.eE+-]+)[,)]", text)
        if not m:
            raise RuntimeError("%s: no critical step in dem's output (exit %d)" % (log, rc))
        e = re.search(r"estimate ([0-9.eE+-]+)\)", text)
        return float(m.group(1)), float(e.group(1)) if e else None

    def trial(self, integrator, dt):
        stem = os.path.join(self.out, "%s_dt%.4g" % (integrator, dt))
        done = stem + ".json"
        if os.path.exists(done):
            return json.load(open(done))
        scene = choices.merge(self.base, {"run": {"dt": dt, "integrator": integrator}})
        scene = choices.consolidation_scene(scene, self.consolidate, 40)
        # A fixed length instead of the settle rule: every trial is the same protocol, and the
        # layer is still compacting at its end (the harder test).
        scene["run"].pop("settle", None)
        scene["run"]["steps"] = int(round(self.a.consolidation / dt))
        with open(stem + "_consolidation.json", "w") as f:
            json.dump(scene, f, indent=1)
        r = {"integrator": integrator, "dt": dt}
        rc, last = self.dem([stem + "_consolidation.json"], stem + "_consolidated.h5",
                            stem + "_consolidation.log")
        if rc == 0:
            with open(stem + "_drive.json", "w") as f:
                json.dump(choices.shear_drive({}, 40, 0.004), f, indent=1)
            start = self.end_time(stem + "_consolidated.h5")
            rc, last = self.dem(["--restart", stem + "_consolidated.h5", "--drive",
                                 stem + "_drive.json", "--until", repr(start + self.a.shear)],
                                stem + "_shear.h5", stem + "_shear.log")
            r["stage"] = "shear"
        else:
            r["stage"] = "consolidation"
        r["blow_up"] = rc != 0 and "blow-up" in last
        if rc != 0 and not r["blow_up"]:
            raise RuntimeError("%s: dem exit %d without a blow-up: %s" % (stem, rc, last))
        r["message"] = last if rc != 0 else ""
        if rc == 0:
            r.update(self.kinetic(stem + "_shear.h5"))
        with open(done + ".tmp", "w") as f:
            json.dump(r, f, indent=1)
        os.replace(done + ".tmp", done)
        return r

    @staticmethod
    def end_time(path):
        import h5py
        with h5py.File(path, "r") as f:
            return float(f["series/time"][-1])

    @staticmethod
    def kinetic(path):
        import h5py
        import numpy as np
        with h5py.File(path, "r") as f:
            k = f["series/kinetic_energy"][:]
        half = k[len(k) // 2:]
        return {"k_median": float(np.median(k)), "k_max": float(k.max()),
                "k_median_second_half": float(np.median(half)),
                "finite": bool(np.all(np.isfinite(k)))}

    def build(self):
        crit, estimate = self.critical()
        rows = []
        for integrator in INTEGRATORS:
            ref, failures = None, 0
            for f in [PAPER_DT / crit] + [x for x in self.a.factors if x * crit > PAPER_DT * 1.01]:
                dt = float("%.4g" % (f * crit))
                print("[stability] %s dt %.4g (%.2f x sqrt(m/k))" % (integrator, dt, dt / crit),
                      flush=True)
                r = self.trial(integrator, dt)
                r["factor"] = dt / crit
                if ref is None and not r["blow_up"]:
                    ref = r
                r["k_growth"] = (r["k_median"] / ref["k_median"]
                                 if ref and "k_median" in r and ref["k_median"] > 0 else None)
                r["failed"] = r["blow_up"] or (r["k_growth"] is not None
                                               and r["k_growth"] > GROWTH)
                rows.append(r)
                failures = failures + 1 if r["failed"] else 0
                if failures >= 2:
                    break
        doc = {"critical_single_contact": crit, "estimate": estimate, "guard": GUARD * crit,
               "paper_dt": PAPER_DT, "growth": GROWTH,
               "consolidation_t0": self.a.consolidation, "shear_t0": self.a.shear, "rows": rows, "limits": limits(rows)}
        with open(os.path.join(self.out, "stability.json"), "w") as f:
            json.dump(doc, f, indent=1)
        table = markdown(doc)
        with open(os.path.join(self.out, "stability.md"), "w") as f:
            f.write(table)
        chart(doc, os.path.join(self.out, "fig_stability"))
        return table


def limits(rows):
    """Per integrator: the largest dt that ran and the smallest that failed."""
    out = {}
    for integrator in INTEGRATORS:
        ok = [r["dt"] for r in rows if r["integrator"] == integrator and not r["failed"]]
        bad = [r["dt"] for r in rows if r["integrator"] == integrator and r["failed"]]
        out[integrator] = {"largest_stable": max(ok) if ok else None,
                           "smallest_failed": min(bad) if bad else None}
    return out


def markdown(doc):
    crit = doc["critical_single_contact"]
    lines = ["| integrator | dt | dt / sqrt(m/k) | outcome | K median (shear) | K vs paper dt |",
             "| --- | ---: | ---: | --- | ---: | ---: |"]
    for r in doc["rows"]:
        if r["blow_up"]:
            outcome = "blow-up in the %s" % r["stage"]
        elif r["failed"]:
            outcome = "energy growth"
        else:
            outcome = "ran"
        k = "%.3g" % r["k_median"] if "k_median" in r else "—"
        g = "%.2f" % r["k_growth"] if r.get("k_growth") is not None else "—"
        lines.append("| %s | %.4g | %.2f | %s | %s | %s |" % (
            r["integrator"], r["dt"], r["dt"] / crit, outcome, k, g))
    lines.append("")
    lines.append("single-contact sqrt(m/k) = %.4g; dem's spin-and-coordination estimate %s; the "
                 "guard refuses past %.4g; a failure: a blow-up, or K median > %g x the paper "
                 "step's" % (crit, "%.4g" % doc["estimate"] if doc.get("estimate") else "n/a",
                             doc["guard"], doc["growth"]))
    return "\n".join(lines) + "\n"


def chart(doc, base):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    crit = doc["critical_single_contact"]
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, integrator in enumerate(INTEGRATORS):
        rows = [r for r in doc["rows"] if r["integrator"] == integrator]
        for r in rows:
            ax.plot(r["dt"] / crit, k, "x" if r["failed"] else "o",
                    color="tab:red" if r["failed"] else "tab:green", ms=9)
    lines = [(doc["paper_dt"], "paper dt", "k")]
    if doc.get("estimate"):
        lines.append((doc["estimate"], "estimate (warns past)", "tab:orange"))
    lines.append((doc["guard"], "guard (refuses past)", "tab:red"))
    for x, label, color in lines:
        ax.axvline(x / crit, color=color, ls=":", lw=1)
        ax.annotate(label, (x / crit, 1.3), fontsize=8, rotation=90, va="top", color=color,
                    xytext=(2, 0), textcoords="offset points")
    for r in doc["rows"]:
        if r.get("k_growth") is not None:
            ax.annotate("K x%.1f" % r["k_growth"], (r["dt"] / crit, INTEGRATORS.index(
                r["integrator"])), fontsize=7, xytext=(-10, -16), textcoords="offset points")
    ax.set_yticks(range(len(INTEGRATORS)), INTEGRATORS)
    ax.set_ylim(-0.5, len(INTEGRATORS) - 0.5 + 0.5)
    ax.set_xlabel("dt / sqrt(m/k) of the stiffest, lightest particle (dem's single-contact estimate)")
    ax.set_title("Paper scene at 40 MPa: ran (o) or failed (x)")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig("%s.tmp.%s" % (base, ext), dpi=120, format=ext)
        os.replace("%s.tmp.%s" % (base, ext), "%s.%s" % (base, ext))
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "stability"),
                    help="work and result folder")
    ap.add_argument("--scale", choices=sorted(SCALES), default="paper")
    ap.add_argument("--consolidation", type=float, default=3.0,
                    help="t0 of consolidation under the servos (damping 100)")
    ap.add_argument("--shear", type=float, default=1.0, help="t0 of shear after consolidation")
    ap.add_argument("--factors", type=float, nargs="+", default=list(FACTORS),
                    help="the steps past the paper's, as multiples of sqrt(m/k) (ascending)")
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "bin", "dem"))
    a = ap.parse_args(argv)
    if not (a.shear > 0 and a.consolidation > 0):
        ap.error("--shear and --consolidation must be positive")
    if not all(f > 0 for f in a.factors) or a.factors != sorted(a.factors):
        ap.error("--factors must be positive and ascending")

    def body():
        if not os.access(a.dem, os.X_OK):
            raise BadInput("%s: no dem executable (build first: bash scripts/build)" % a.dem)
        sys.stdout.write(Sweep(a).build())
        return 0
    return guarded("sweep.py", body)


if __name__ == "__main__":
    sys.exit(main())
