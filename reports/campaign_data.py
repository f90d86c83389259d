"""The report's view of a campaign folder: the rows as plain dicts (NULL as None), the pairing of
perturbed runs with their references, and run files as NaN-filled arrays. The reading itself is
the package gouge's (python/gouge); this module only arranges it for drawing.

Every reader tolerates missing pieces: a run without an output, a file that does not open, a
series that is absent come back as None / NaN, and the reason is kept so the report can say why a
figure was skipped.
"""
import glob
import os
import sys

import numpy as np


def _package_paths():
    """Where the package gouge sits relative to these scripts: the source tree's python/, or, for
    scripts installed in P/share/gouge/reports, P/lib/python3*/dist-packages."""
    paths = []
    for here in (os.path.dirname(os.path.realpath(__file__)),
                 os.path.dirname(os.path.abspath(__file__))):
        prefix = os.path.normpath(os.path.join(here, "..", "..", ".."))
        paths += [os.path.join(here, "..", "python")] + \
            sorted(glob.glob(os.path.join(prefix, "lib", "python3*", "dist-packages")))
    return paths


for _path in _package_paths():
    if os.path.isfile(os.path.join(_path, "gouge", "__init__.py")):
        sys.path.insert(0, os.path.normpath(_path))
        break
import gouge  # noqa: E402
from gouge import BadInput, MPA_TO_MODEL, SERIES, GROUPS  # noqa: E402,F401


class Campaign:
    """The database of one campaign folder, read once into plain dicts."""

    def __init__(self, folder):
        self.data = gouge.Campaign(folder)
        self.folder = self.data.folder
        self.db_path = self.data.db_path
        self.campaigns = self.data.records("campaigns")
        self.runs = self.data.records("runs")
        self.fork_points = self.data.records("fork_points")
        self.measures = self.data.records("measures")
        self.run_by_id = {r["id"]: r for r in self.runs}
        self._series_cache = {}
        self.problems = []  # one line per run file that could not be read

    # --- selections -------------------------------------------------------------------------
    def references(self):
        return sorted((r for r in self.runs if r["kind"] == "reference"),
                      key=lambda r: (r["pressure_mpa"], r["id"]))

    def pressures(self):
        return sorted({r["pressure_mpa"] for r in self.runs
                       if r["kind"] in ("reference", "perturbed")})

    def reference_for(self, run):
        """The reference run a perturbed run was forked from: its parent if that is a reference,
        else the (first) reference at the same pressure and campaign."""
        p = self.run_by_id.get(run.get("parent"))
        if p is not None and p["kind"] == "reference":
            return p
        for r in self.references():
            if r["pressure_mpa"] == run["pressure_mpa"] and r["campaign_id"] == run["campaign_id"]:
                return r
        for r in self.references():
            if r["pressure_mpa"] == run["pressure_mpa"]:
                return r
        return None

    def fork_point(self, reference_id, vibration_index):
        for f in self.fork_points:
            if f["reference_id"] == reference_id and f["vibration_index"] == vibration_index:
                return f
        return None

    def events(self):
        """One dict per perturbed run that has measures: the run's columns plus its measures,
        plus 'tau_level' (reference shear stress at t', model units, or NaN) and 'reference_id'."""
        meas = {m["run_id"]: m for m in self.measures}
        out = []
        for r in self.runs:
            if r["kind"] != "perturbed" or r["id"] not in meas:
                continue
            e = dict(r)
            e.update({k: v for k, v in meas[r["id"]].items() if k != "run_id"})
            ref = self.reference_for(r)
            e["reference_id"] = ref["id"] if ref else None
            e["tau_level"] = self.shear_level(ref, r.get("vibration_index"), r.get("t_prime"))
            e["amplitude"] = float(e["amplitude"]) if e["amplitude"] is not None else float("nan")
            out.append(e)
        out.sort(key=lambda e: (e["pressure_mpa"], e["vibration_index"] if e["vibration_index"]
                                is not None else -1, e["amplitude"]))
        return out

    def shear_level(self, ref, vibration_index, t_prime):
        """Reference shear stress at the vibration time (model units): fork_points.shear_stress,
        else interpolated from the reference's /series/shear_stress, else
        fork_points.mu * sigma_n, else NaN."""
        if ref is None:
            return float("nan")
        fp = self.fork_point(ref["id"], vibration_index) if vibration_index is not None else None
        if fp is not None and fp.get("shear_stress") is not None:
            return float(fp["shear_stress"])
        if t_prime is None and fp is not None:
            t_prime = fp["t_prime"]
        if t_prime is not None:
            s = self.series(ref)
            if s is not None and np.isfinite(s["shear_stress"]).any():
                t, tau = s["time"], s["shear_stress"]
                ok = np.isfinite(t) & np.isfinite(tau)
                if ok.sum() >= 2 and t[ok][0] <= t_prime <= t[ok][-1]:
                    return float(np.interp(t_prime, t[ok], tau[ok]))
        if fp is not None and fp.get("mu") is not None:
            return float(fp["mu"]) * ref["pressure_mpa"] * MPA_TO_MODEL
        return float("nan")

    def vibration_times(self, ref):
        """Sorted {vibration_index: t'} of a reference: its fork points, plus t' of perturbed
        runs forked from it (for campaigns whose fork points are not yet recorded)."""
        vt = {}
        for f in self.fork_points:
            if f["reference_id"] == ref["id"]:
                vt[f["vibration_index"]] = float(f["t_prime"])
        for r in self.runs:
            if (r["kind"] == "perturbed" and r.get("t_prime") is not None
                    and r.get("vibration_index") is not None
                    and r["vibration_index"] not in vt):
                rr = self.reference_for(r)
                if rr is not None and rr["id"] == ref["id"]:
                    vt[r["vibration_index"]] = float(r["t_prime"])
        return dict(sorted(vt.items()))

    # --- run files --------------------------------------------------------------------------
    def output_path(self, run):
        return gouge.Run(self.folder, run).path

    def _problem(self, run, what):
        line = "run %s (%s, %g MPa) %s" % (run["id"][:12], run["kind"], run["pressure_mpa"], what)
        if line not in self.problems:
            self.problems.append(line)

    def _read(self, run, how):
        """how(gouge.Run), or None with the reason in problems."""
        r = gouge.Run(self.folder, run)
        if r.path is None:
            self._problem(run, "has no output file recorded")
            return None
        if not os.path.isfile(r.path):
            self._problem(run, "output %s does not exist" % os.path.relpath(r.path, self.folder))
            return None
        try:
            return how(r)
        except gouge.RunFileError as e:
            self._problem(run, "output %s" % str(e).replace(r.path + ": ", os.path.relpath(
                r.path, self.folder) + ": "))
            return None
        finally:
            for line in r.problems:
                self._problem(run, line)

    def series(self, run):
        """{name: float array} for every name in SERIES (NaN-filled if absent), or None when the
        run has no readable file or no /series/time. Cached per run."""
        if run is None:
            return None
        if run["id"] not in self._series_cache:
            got = self._read(run, gouge.Run.series_arrays)
            if got is not None:
                nan = np.full(got["time"].size, np.nan)
                got = {name: got.get(name, nan.copy()) for name in SERIES}
            self._series_cache[run["id"]] = got
        return self._series_cache[run["id"]]

    def state(self, run):
        """(radius, group) arrays of the final state, or None."""
        st = self._read(run, gouge.Run.state)
        if st is None:
            return None
        if "radius" not in st or "group" not in st:
            self._problem(run, "output has no /state/radius and /state/group")
            return None
        radius = np.asarray(st["radius"], dtype=float).ravel()
        group = np.asarray(st["group"]).astype(int).ravel()
        if radius.size != group.size:
            self._problem(run, "/state/radius and /state/group differ in length")
            return None
        return radius, group

    def scene(self, run):
        """The /scene JSON of a run file as a dict, or None."""
        return self._read(run, gouge.Run.scene)
