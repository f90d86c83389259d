#!/usr/bin/python3
"""The table of choices of docs/regimes.md: each choice the paper leaves open, measured alone.

choices.py [--out DIR] [--scale paper|smoke] [--only NAME ...] [--shear T0] [--jobs N]
           [--consolidated P=RUN.h5 ...] [--dem PATH] [--choices FILE]

For every choice of scripts/regimes/choices.json and both pressures (4 and 40 MPa): consolidate
the choice's scene (shared by the choices that leave the scene alone), at 40 MPa pre-shear 1 L0
at V = 0.2 unless the choice says no, then shear at the paper's V = 0.004 for --shear t0, by
`dem run`, one thread a run, --jobs runs at once. Every stage is a file in DIR: an interrupted
table continues where it stopped; another --shear writes its shears and table beside the
default ones (names ending _<T>t0) and continues the longest shorter shear of a row. Then each shear's second part (from 1 t0 after its start) is
summarised by reports/regime.py (the one definition of a slip) with error bars from 5 block
means, with the σn hold and the fraction of a 500/1000/1500 Hz vibration of the outer sheet that
reaches the roughness layer (scripts/regimes/transmission.py, on the shear's end state), scored
against the paper's statements, and written to DIR/choices.json, DIR/choices.md and
DIR/<choice>.png.

--consolidated 40=RUN.h5 reuses a finished consolidation of the baseline scene at that pressure
(e.g. a campaign's). --scale smoke runs the smoke scene for seconds: a check of the machinery.
Cost at paper size: ~1e6 steps a pressure per 15 t0 of shear (~7 min on one core), plus 0.3e6
for a pre-shear and ~1e6 for a consolidation; the full table ~1.5 h on two cores.
"""
import argparse
import concurrent.futures
import copy
import glob
import hashlib
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "reports"))
sys.path.insert(0, os.path.join(ROOT, "python"))
import gouge  # noqa: E402  the one reader of run files
import regime  # noqa: E402  the one definition of a slip
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import transmission  # noqa: E402  what of the vibration reaches the roughness layer
from cli import BadInput, guarded  # noqa: E402

MPA = gouge.MPA_TO_MODEL  # model stress units per MPa
PRESSURES = (4, 40)
PAPER = {4: {"mu": (0.2, 0.3), "regime": "steady sliding"},
         40: {"mu": (0.1, 0.3), "regime": "stick-slip, K jumps of 2-3 orders"}}
# Vibration frequencies (1/t0) whose transmission to the roughness layer each row reports; the
# paper's is 1000, near the block's cut-off (docs/regimes.md §9).
TRANSMISSION_HZ = (500, 1000, 1500)
SCALES = {
    # the campaign whose scene and consolidation protocol a row uses, pre-shear length (t0),
    # the ramp skipped before statistics, the default shear length
    "paper": {"campaign": "campaigns/paper.json", "preshear_t0": 5.0, "skip_t0": 1.0,
              "shear_t0": 15.0},
    "smoke": {"campaign": "campaigns/smoke.json", "preshear_t0": 0.05, "skip_t0": 0.02,
              "shear_t0": 0.15, "consolidation": {"servo_gain": 1e-5}},  # it has no 4 MPa
}


def merge(base, patch):
    """`patch` merged into a copy of `base`: objects key by key, 'materials' entry by entry
    (an entry replaces the one with the same 'between'), anything else replaced."""
    out = copy.deepcopy(base)
    for key, value in patch.items():
        if key == "materials" and isinstance(out.get(key), list):
            mats = out[key]
            for m in value:
                same = [i for i, b in enumerate(mats)
                        if sorted(b.get("between", [])) == sorted(m.get("between", []))]
                if same:
                    mats[same[0]] = copy.deepcopy(m)
                else:
                    mats.append(copy.deepcopy(m))
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def consolidation_scene(scene, c, pressure):
    """The campaign's consolidation stage (orchestrator/plan/plan.cpp, consolidation_scene): the
    outer sheets on servos at the pressure, the campaign's damping and settle rule."""
    scene = copy.deepcopy(scene)
    sigma = pressure * MPA
    for b in scene["boundary_sets"]:
        if b.get("name") in ("substrate_outer", "driver_outer"):
            b.pop("x", None)
            b.pop("z", None)
            b["y"] = {"servo": {"stress": sigma,
                                "push": "+" if b["name"] == "substrate_outer" else "-",
                                "gain": c["servo_gain"], "max_speed": c["max_speed"]}}
    scene["damping"] = c["damping"]
    if "materials" in c:
        scene["materials"] = c["materials"]
    run = scene["run"]
    run.pop("until", None)
    run["steps"] = int(c["max_time"] / run.get("dt", 1.5e-5))
    run["settle"] = {"stress": sigma, "tolerance": c["tolerance"],
                     "kinetic_energy": c["kinetic_energy"], "hold": c["hold"]}
    if c.get("at_limit", "fail") != "fail":
        run["settle"]["at_limit"] = c["at_limit"]
    scene["observe"] = dict(scene.get("observe", {}), stress_set="driver_outer",
                            bottom_set="substrate_outer")
    return scene


def at_pressure(doc, pressure):
    """Every servo's and the settle rule's stress set to `pressure` (MPa)."""
    doc = copy.deepcopy(doc)
    for s in doc.get("boundary_sets", []):
        for axis in ("x", "y", "z"):
            servo = s.get(axis, {}).get("servo") if isinstance(s.get(axis), dict) else None
            if servo is not None:
                servo["stress"] = pressure * MPA
    settle = doc.get("run", {}).get("settle")
    if settle is not None:
        settle["stress"] = pressure * MPA
    return doc


def shear_drive(patch, pressure, velocity):
    """The drive of a shear from a consolidated state (campaigns/scenes/shear_40MPa.json with
    `patch` merged): the servos at `pressure` (MPa), the driver's outer sheet at `velocity`."""
    doc = load_json(os.path.join(ROOT, "campaigns/scenes/shear_40MPa.json"))
    doc = at_pressure(merge(doc, patch), pressure)
    for s in doc.get("boundary_sets", []):
        if s.get("name") == "driver_outer":
            s["x"]["velocity"] = velocity
    return doc


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise BadInput("%s: %s" % (path, e.strerror))
    except ValueError as e:
        raise BadInput("%s: not JSON (%s)" % (path, e))


def digest(doc):
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:12]


class Table:
    def __init__(self, a):
        self.a, self.out, self.scale = a, os.path.abspath(a.out), SCALES[a.scale]
        self.dem = os.path.abspath(a.dem)
        spec = load_json(a.choices)
        self.choices = [c for c in spec.get("choices", []) if not a.only or c["name"] in a.only]
        missing = set(a.only or []) - {c["name"] for c in self.choices}
        if missing:
            raise BadInput("%s: no choice named %s" % (a.choices, ", ".join(sorted(missing))))
        campaign_file = os.path.join(ROOT, self.scale["campaign"])
        campaign = load_json(campaign_file)
        self.base = load_json(os.path.join(os.path.dirname(campaign_file), campaign["scene"]))
        self.consolidate = dict(campaign["consolidation"], **self.scale.get("consolidation", {}))
        # A layer that keeps creeping under its servos (the paper scene at 4 MPa) is accepted
        # on its stress at the cap, as paper.json's campaign does.
        self.consolidate["at_limit"] = "accept_stress"
        self.shear_t0 = a.shear if a.shear else self.scale["shear_t0"]
        # Another shear length than the scale's own writes its stages and table beside the
        # default ones, named by it; a longer one continues the longest shorter shear there is.
        self.tag = "" if self.shear_t0 == self.scale["shear_t0"] else "_%gt0" % self.shear_t0
        self.reused = {}
        for item in a.consolidated or []:
            p, _, path = item.partition("=")
            if p not in ("4", "40") or not os.path.isfile(path):
                raise BadInput("--consolidated %s: expected 4=FILE or 40=FILE of an existing "
                               "run file" % item)
            self.reused[int(p)] = os.path.abspath(path)
        os.makedirs(self.out, exist_ok=True)

    # --- the stages ---------------------------------------------------------------------------

    def run(self, args, out, log, choice):
        """One `dem run`, unless its output exists (then the stage is done). A choice with
        "force": true runs past dem's time-step guard (dt_safety 0.75 of sqrt(m/k) by default)."""
        if os.path.isfile(out):
            return out
        cmd = [self.dem, "run"] + args + ["--out", out, "--threads", "1"] + \
            (["--force"] if choice.get("force") else [])
        with open(log, "w") as f:
            f.write(" ".join(cmd) + "\n")
            f.flush()
            p = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
        if p.returncode != 0:
            raise RuntimeError("%s failed (exit %d): see %s" % (out, p.returncode, log))
        return out

    def end_time(self, path):
        return float(gouge.run_file(path).series_arrays()["time"][-1])

    def consolidation(self, choice, pressure):
        scene = consolidation_scene(merge(self.base, choice.get("scene", {})),
                                    self.consolidate, pressure)
        if not choice.get("scene") and pressure in self.reused:
            return self.reused[pressure], scene
        key = "consolidated_%dMPa_%s" % (pressure, digest(scene))
        path = os.path.join(self.out, key + ".json")
        with open(path, "w") as f:
            json.dump(scene, f, indent=1)
        return self.run([path], os.path.join(self.out, key + ".h5"),
                        os.path.join(self.out, key + ".log"), choice), scene

    def patch(self, name, choice, pressure, velocity):
        doc = shear_drive(choice.get("shear", {}), pressure, velocity)
        path = os.path.join(self.out, "%s_%dMPa_%s.json" % (choice["name"], pressure, name))
        with open(path, "w") as f:
            json.dump(doc, f, indent=1)
        return path

    def shear(self, choice, pressure):
        name = choice["name"]
        start, _ = self.consolidation(choice, pressure)
        stem = os.path.join(self.out, "%s_%dMPa" % (name, pressure))
        if pressure == 40 and choice.get("preshear", True):
            t = self.end_time(start) + self.scale["preshear_t0"]
            start = self.run(["--restart", start, "--drive",
                              self.patch("preshear", choice, pressure, 0.2), "--until", repr(t)],
                             stem + "_preshear.h5", stem + "_preshear.log", choice)
        t_start = self.end_time(start)
        until = t_start + self.shear_t0
        out, log = stem + "_shear%s.h5" % self.tag, stem + "_shear%s.log" % self.tag
        shorter = None if os.path.isfile(out) else self.shorter_shear(stem, until)
        if shorter:  # a restart continues it bit for bit, its drive and series included
            return self.run(["--restart", shorter, "--until", repr(until)], out, log,
                            choice), t_start
        out = self.run(["--restart", start, "--drive",
                        self.patch("shear", choice, pressure, 0.004), "--until", repr(until)],
                       out, log, choice)
        return out, t_start

    def shorter_shear(self, stem, until):
        """The longest finished shear of this row (another --shear) that ends before `until`."""
        best, best_end = None, -1.0
        for path in glob.glob(glob.escape(stem) + "_shear*.h5"):
            end = self.end_time(path)
            if end < until - 1e-9 and end > best_end:
                best, best_end = path, end
        return best

    def transmission(self, choice, pressure, state):
        """What reaches the substrate's roughness layer of a vibration of the outer sheet, per
        frequency, on the shear's end state (scripts/regimes/transmission.py); a stage file."""
        folder = os.path.join(self.out, "%s_%dMPa_transmission%s" % (choice["name"], pressure,
                                                                   self.tag))
        path = os.path.join(folder, "transmission.json")
        if not os.path.isfile(path):
            transmission.Measurement(self.dem, state, folder, TRANSMISSION_HZ, 1e-5,
                                     choice.get("force", False)).measure()
        doc = load_json(path)
        return {"%g" % r["frequency"]: r["substrate_roughness"]["transmission"]
                for r in doc["rows"]}

    # --- the measures -------------------------------------------------------------------------

    def measure(self, path, t_start, pressure):
        import numpy as np
        s = gouge.run_file(path).series_arrays()
        # run files of format version 3 on: K without its 5 largest particle contributions
        bulk = s.get("kinetic_energy_bulk", np.full_like(s["time"], np.nan))
        sel = s["time"] >= t_start + self.scale["skip_t0"]
        t, mu, k = s["time"][sel], s["mu"][sel], s["kinetic_energy"][sel]
        if len(t) < 50:
            raise RuntimeError("%s: only %d samples after the ramp" % (path, len(t)))
        r = regime.summary(t, mu, k, k_bulk=bulk[sel])
        blocks = np.array_split(mu, 5)
        means = np.array([b.mean() for b in blocks])
        sigma = s["normal_stress"][sel] / (pressure * MPA)
        r.update({"t_from": float(t[0]), "t_to": float(t[-1]),
                  "mu_err": float(means.std(ddof=1) / np.sqrt(len(means))),
                  "sigma_n_rel_p5": float(np.percentile(sigma, 5)),
                  "sigma_n_rel_p95": float(np.percentile(sigma, 95)),
                  "thickness_mean": float(s["thickness"][sel].mean()),
                  "series": {"t": t, "mu": mu, "k": k}})
        return r

    @staticmethod
    def score(rows):
        """Pass/fail per statement of the paper, and a distance (the sum of how far the mu means
        sit outside the paper's ranges)."""
        out, distance = {}, 0.0
        for p in PRESSURES:
            r = rows.get(p)
            if r is None:
                continue
            lo, hi = PAPER[p]["mu"]
            out["mu_%d" % p] = bool(lo <= r["mu_p5"] and r["mu_p95"] <= hi)
            distance += max(0.0, lo - r["mu_mean"]) + max(0.0, r["mu_mean"] - hi)
        if 40 in rows:
            r = rows[40]
            out["stick_slip_40"] = bool(r["slip_count"] >= 2 and r["slip_recurrence_median"] > 0.3)
            out["k_jumps_100x_40"] = bool(regime.layer_jump(r) >= 100)
        if 4 in rows and 40 in rows:
            jump4, jump40 = regime.layer_jump(rows[4]), regime.layer_jump(rows[40])
            out["k_jumps_smaller_4"] = bool(not rows[4]["slip_count"] or jump4 * 3 < jump40)
        out["distance"] = distance
        return out

    def figure(self, name, rows):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(2, 1, figsize=(9, 5), sharex=False)
        for p, r in sorted(rows.items()):
            s = r["series"]
            ax[0].plot(s["t"] - s["t"][0], s["mu"], lw=0.6, label="%d MPa" % p)
            ax[1].semilogy(s["t"] - s["t"][0], s["k"], lw=0.6, label="%d MPa" % p)
        ax[0].set_ylabel("μ")
        ax[1].set_ylabel("K")
        ax[1].set_xlabel("t − start of statistics (t0)")
        ax[0].legend(loc="upper right")
        ax[0].set_title(name)
        fig.tight_layout()
        path = os.path.join(self.out, name + self.tag + ".png")
        fig.savefig(path + ".tmp.png", dpi=90)
        plt.close(fig)
        os.replace(path + ".tmp.png", path)

    # --- the table ----------------------------------------------------------------------------

    def build(self):
        # Consolidations first (shared ones once), then the shears, --jobs at a time.
        with concurrent.futures.ThreadPoolExecutor(max_workers=self.a.jobs) as pool:
            cons = {}
            for c in self.choices:
                for p in PRESSURES:
                    key = (json.dumps(c.get("scene", {}), sort_keys=True), p)
                    if key not in cons:
                        cons[key] = pool.submit(self.consolidation, c, p)
            for f in cons.values():
                f.result()
            shears = {(c["name"], p): pool.submit(self.shear, c, p)
                      for c in self.choices for p in PRESSURES}
            results, failures = {}, []
            for (name, p), f in shears.items():
                try:
                    path, t_start = f.result()
                    row = self.measure(path, t_start, p)
                    choice = next(c for c in self.choices if c["name"] == name)
                    row["transmission"] = self.transmission(choice, p, path)
                    results.setdefault(name, {})[p] = row
                except RuntimeError as e:
                    failures.append(str(e))
        table = []
        for c in self.choices:
            rows = results.get(c["name"], {})
            if not rows:
                continue
            self.figure(c["name"], rows)
            table.append({"name": c["name"], "what": c.get("what", ""),
                          "score": self.score(rows),
                          "pressures": {str(p): {k: v for k, v in r.items()
                                                 if k not in ("series", "slips")}
                                        for p, r in rows.items()}})
        doc = {"scale": self.a.scale, "shear_t0": self.shear_t0, "choices": table,
               "failures": failures}
        stem = os.path.join(self.out, "choices" + self.tag)
        with open(stem + ".json.tmp", "w") as f:
            json.dump(doc, f, indent=1)
        os.replace(stem + ".json.tmp", stem + ".json")
        with open(stem + ".md.tmp", "w") as f:
            f.write(markdown(doc))
        os.replace(stem + ".md.tmp", stem + ".md")
        return doc


def markdown(doc):
    def cell(r, p):
        x = r["pressures"].get(str(p))
        if x is None:
            return "—", "—", "—"
        mu = "%.3f ± %.3f (%.3f–%.3f)" % (x["mu_mean"], x["mu_err"], x["mu_p5"], x["mu_p95"])
        every = x["slip_recurrence_median"]
        slips = ("%d, median %.3f" % (x["slip_count"], x["slip_drop_median"]) +
                 (", every %.2f t0" % every if every == every else "")) \
            if x["slip_count"] else "0"
        jumps = "%.0f× (max %.0f×)" % (x["k_jump_median"], x["k_jump_max"]) \
            if x["slip_count"] else "—"
        bulk = x.get("k_jump_median_bulk", float("nan"))
        if x["slip_count"] and bulk == bulk:
            jumps += "; bulk %.0f× (max %.0f×)" % (bulk, x["k_jump_max_bulk"])
        return mu, slips, jumps

    def both(r, what):
        return " / ".join(what(r["pressures"][str(p)]) if str(p) in r["pressures"] else "—"
                          for p in (40, 4))

    def hold(x):
        return "%.3f–%.3f" % (x["sigma_n_rel_p5"], x["sigma_n_rel_p95"])

    def through(x):
        t = x.get("transmission", {}).get("1000")
        return "—" if t is None else "%.2f" % t

    lines = ["| choice | μ 40 MPa (p5–p95) | slips 40 MPa | K jump 40 MPa | μ 4 MPa | "
             "slips 4 MPa | K jump 4 MPa | σn/σ0 p5–p95 (40 / 4) | 1 kHz reaching the "
             "roughness (40 / 4) | passes | distance |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in doc["choices"]:
        m40, s40, k40 = cell(r, 40)
        m4, s4, k4 = cell(r, 4)
        sc = r["score"]
        passed = [k for k, v in sc.items() if k != "distance" and v]
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %.3f |" % (
            r["name"], m40, s40, k40, m4, s4, k4, both(r, hold), both(r, through),
            ", ".join(passed) or "none", sc["distance"]))
    lines += ["", "%s scale, %.3g t0 of shear at V = 0.004 per row; statistics from %.3g t0 "
              "after its start (μ ± the standard error of 5 block means). 1 kHz reaching the "
              "roughness: the substrate roughness layer's mean Y amplitude over the driven "
              "sheet's, A = 1e-5 L0, on the shear's end state (scripts/regimes/transmission.py)."
              % (doc["scale"], doc["shear_t0"], SCALES[doc["scale"]]["skip_t0"])]
    if doc["failures"]:
        lines += ["", "Failed: " + "; ".join(doc["failures"])]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="/tmp/regime-choices", help="work and result folder")
    ap.add_argument("--scale", choices=sorted(SCALES), default="paper")
    ap.add_argument("--only", nargs="+", help="these choices only")
    ap.add_argument("--shear", type=float, help="t0 of shear at V = 0.004 (default per scale)")
    ap.add_argument("--jobs", type=int, default=2, help="dem runs at once (default 2)")
    ap.add_argument("--consolidated", nargs="+", metavar="P=RUN.h5",
                    help="a finished consolidation of the baseline scene at P MPa")
    ap.add_argument("--dem", default=os.path.join(ROOT, "build", "bin", "dem"))
    ap.add_argument("--choices", default=os.path.join(ROOT, "scripts", "regimes",
                                                      "choices.json"))
    a = ap.parse_args(argv)
    if a.jobs < 1 or (a.shear is not None and not a.shear > 0):
        ap.error("--jobs and --shear must be positive")

    def body():
        if not os.access(a.dem, os.X_OK):
            raise BadInput("%s: no dem executable (build first: bash scripts/build)" % a.dem)
        doc = Table(a).build()
        sys.stdout.write(markdown(doc))
        return 1 if doc["failures"] else 0
    return guarded("choices.py", body)


if __name__ == "__main__":
    sys.exit(main())
