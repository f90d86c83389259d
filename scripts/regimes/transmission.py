#!/usr/bin/python3
"""How much of the boundary vibration reaches the roughness layer: the transmission through the
bonded HCP block, per frequency, measured on a sheared state.

transmission.py STATE.h5 --out DIR [--frequencies HZ ...] [--amplitude A] [--dem PATH]

From STATE.h5 (a run file of the shear: its last drive patch keeps the shear going), `dem run`
continues twice: once with the substrate's outer sheet vibrated in Y by the paper's
u(t) = A f(t) sin(2π f0 (t − t′)) (τ = 10/f0 and Tν = 20/f0, the paper's 0.01 and 0.02 at 1 kHz),
once without (the control). Checkpoints every 1/16 period over 3 periods around the envelope's
peak (t′ + Tν/2) give the mean Y of each part of the layer; the vibrated run minus the control is
its response, fitted by a sin + b cos + c at f0. The transmission of a part is its amplitude over
the driven sheet's (which is A f(t) exactly), with its phase lag. One line per frequency and part;
DIR/transmission.json holds the numbers. The checkpoints are deleted once read.
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import gouge  # noqa: E402  the one reader of run files
from cli import BadInput, guarded  # noqa: E402

# /state/group codes (docs/reference/run-file.md) of the parts whose motion is reported.
PARTS = {"substrate_roughness": 2, "gouge": 0, "driver_roughness": 4}
SAMPLES_PER_PERIOD = 16
PERIODS = 3


def read_state(path):
    try:
        with gouge.run_file(path).open() as f:
            scene = json.loads(bytes(f["scene"][:]).decode())
            return {"time": float(f.attrs["time"]), "step": int(f.attrs["step"]),
                    "dt": float(f["run/dt"][0]), "scene": scene}
    except gouge.RunFileError as e:
        raise BadInput(str(e))
    except (OSError, KeyError) as e:
        raise BadInput("%s: not a gouge run file (%s)" % (path, e))


def mean_y(path):
    """Mean Y per part and of the substrate's outer sheet, and the time, of one checkpoint."""
    import numpy as np
    with gouge.run_file(path).open() as f:
        group = f["state/group"][:]
        ids = f["state/id"][:]
        y = f["state/position"][:, 1]
        names = json.loads(bytes(f["boundary/names"][:]).decode())
        outer = f["boundary/%d/members" % names.index("substrate_outer")][:]
        out = {part: float(y[group == g].mean()) for part, g in PARTS.items()}
        out["substrate_outer"] = float(y[np.isin(ids, outer)].mean())
        out["time"] = float(f.attrs["time"])
    return out


def shear_patch(state):
    """The state's last drive patch (the shear), else no change of the motions."""
    patches = state["scene"].get("drive_patches") or []
    patch = dict(patches[-1]["patch"]) if patches else {}
    sets = [dict(s) for s in patch.get("boundary_sets", [])]
    if not any(s.get("name") == "substrate_outer" for s in sets):
        sets.append({"name": "substrate_outer"})
    patch["boundary_sets"] = sets
    return patch


def fit(t, d, omega, t_prime):
    """Amplitude and phase of d(t) ≈ a sin(ω(t − t′)) + b cos(ω(t − t′)) + c (least squares)."""
    import numpy as np
    s = omega * (np.asarray(t) - t_prime)
    m = np.column_stack([np.sin(s), np.cos(s), np.ones_like(s)])
    (a, b, _), *_ = np.linalg.lstsq(m, np.asarray(d), rcond=None)
    return math.hypot(a, b), math.atan2(b, a)


class Measurement:
    """`force` passes dem's --force (a scene past the time-step guard, e.g. ESyS's defaults)."""

    def __init__(self, dem, state, out, frequencies, amplitude, force=False):
        self.dem, self.state_path, self.out = dem, state, os.path.abspath(out)
        self.amplitude, self.force = amplitude, force
        self.state = read_state(state)
        self.dt = self.state["dt"]
        os.makedirs(self.out, exist_ok=True)
        # t′ is 6τ after the state, where f is 6e-6 of its peak: the drive starts smoothly.
        self.plan = {}
        for f0 in frequencies:
            tau, duration = 10.0 / f0, 20.0 / f0
            t_prime = self.state["time"] + 6.0 * tau
            period_steps = 1.0 / (f0 * self.dt)
            every = max(1, int(round(period_steps / SAMPLES_PER_PERIOD)))
            n = int(math.ceil(PERIODS * period_steps / every))
            centre = int(round((t_prime + duration / 2) / self.dt))
            steps = [centre - n // 2 * every + k * every for k in range(n + 1)]
            self.plan[f0] = {"tau": tau, "duration": duration, "t_prime": t_prime,
                             "steps": steps}

    def run(self, name, patch, steps):
        patch_path = os.path.join(self.out, name + ".json")
        with open(patch_path, "w") as f:
            json.dump(patch, f, indent=1)
        out = os.path.join(self.out, name + ".h5")
        until = (max(steps) + 1) * self.dt
        cmd = [self.dem, "run", "--restart", self.state_path, "--drive", patch_path,
               "--until", repr(until), "--out", out, "--threads", "1"] + \
            (["--force"] if self.force else []) + \
            ["--checkpoint-at"] + [repr(s * self.dt) for s in steps]
        with open(os.path.join(self.out, name + ".log"), "w") as log:
            p = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
        if p.returncode != 0:
            raise RuntimeError("%s failed (exit %d): see %s.log" %
                               (" ".join(cmd[:3]), p.returncode, os.path.join(self.out, name)))
        stem = out[:-3]
        series = {}
        for s in steps:
            cp = "%s_%012d.h5" % (stem, s)
            if not os.path.isfile(cp):
                raise RuntimeError("%s: missing; dem wrote no checkpoint at step %d" % (cp, s))
            series[s] = mean_y(cp)
            os.remove(cp)
            if os.path.exists(cp[:-3] + ".xmf"):
                os.remove(cp[:-3] + ".xmf")
        for junk in (out, out[:-3] + ".xmf"):
            if os.path.exists(junk):
                os.remove(junk)
        return series

    def measure(self):
        all_steps = sorted({s for p in self.plan.values() for s in p["steps"]})
        control = self.run("control", shear_patch(self.state), all_steps)
        rows = []
        for f0, p in sorted(self.plan.items()):
            patch = shear_patch(self.state)
            for s in patch["boundary_sets"]:
                if s["name"] == "substrate_outer":
                    s["y"] = {"vibration": {"amplitude": self.amplitude, "frequency": f0,
                                            "tau": p["tau"], "duration": p["duration"],
                                            "t_prime": p["t_prime"]}}
            vibrated = self.run("f%g" % f0, patch, p["steps"])
            t = [vibrated[s]["time"] for s in p["steps"]]
            omega = 2 * math.pi * f0
            driven, phase0 = fit(t, [vibrated[s]["substrate_outer"] - control[s]["substrate_outer"]
                                     for s in p["steps"]], omega, p["t_prime"])
            # f at the envelope's peak (t′ + Tν/2) is tanh(Tν / 2τ) = tanh(1).
            row = {"frequency": f0, "amplitude": self.amplitude, "driven": driven,
                   "envelope_peak": math.tanh(p["duration"] / (2 * p["tau"]))}
            for part in PARTS:
                amp, phase = fit(t, [vibrated[s][part] - control[s][part] for s in p["steps"]],
                                 omega, p["t_prime"])
                lag = (phase0 - phase) % (2 * math.pi)
                row[part] = {"transmission": amp / driven if driven > 0 else float("nan"),
                             "lag_periods": lag / (2 * math.pi)}
            rows.append(row)
        doc = {"state": os.path.abspath(self.state_path), "time": self.state["time"],
               "amplitude": self.amplitude, "rows": rows}
        tmp = os.path.join(self.out, "transmission.json.tmp")
        with open(tmp, "w") as f:
            json.dump(doc, f, indent=1)
        os.replace(tmp, os.path.join(self.out, "transmission.json"))
        return doc


def table(doc):
    lines = ["| f0 | driven amplitude | " + " | ".join(PARTS) + " |",
             "| --- | --- | " + " | ".join("---" for _ in PARTS) + " |"]
    for r in doc["rows"]:
        lines.append("| %g | %.3g | " % (r["frequency"], r["driven"]) + " | ".join(
            "%.3f (lag %.2f) " % (r[p]["transmission"], r[p]["lag_periods"]) for p in PARTS) +
            "|")
    return "\n".join(lines) + "\n"


def main(argv=None):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("state", help="a run file of the shear (HDF5)")
    ap.add_argument("--out", required=True, help="work and result folder")
    ap.add_argument("--frequencies", type=float, nargs="+", default=[250, 500, 1000, 2000],
                    help="f0 per vibration (1/t0; the paper's is 1000)")
    ap.add_argument("--amplitude", type=float, default=1e-5, help="A (L0), default 1e-5")
    ap.add_argument("--dem", default=os.path.join(root, "build", "bin", "dem"))
    ap.add_argument("--force", action="store_true", help="pass --force to dem")
    a = ap.parse_args(argv)
    if not a.amplitude > 0 or not all(f > 0 for f in a.frequencies):
        ap.error("--amplitude and --frequencies must be positive")

    def body():
        if not os.access(a.dem, os.X_OK):
            raise BadInput("%s: no dem executable (build first: bash scripts/build)" % a.dem)
        if not os.path.isfile(a.state):
            raise BadInput("%s: no such run file" % a.state)
        doc = Measurement(a.dem, a.state, a.out, a.frequencies, a.amplitude, a.force).measure()
        sys.stdout.write(table(doc))
        return 0
    return guarded("transmission.py", body)


if __name__ == "__main__":
    sys.exit(main())
