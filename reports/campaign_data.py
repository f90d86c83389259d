"""Reading a campaign folder: DIR/campaign.db (schema db/migrations/*.sql) and the HDF5
run files that runs.output names (relative to DIR).

Nothing here draws; make_report.py does. Every reader tolerates missing pieces: a run without an
output, a file that does not open, a series that is absent come back as None / NaN, and the reason
is kept so the report can say why a figure was skipped.
"""
import json
import os
import sqlite3

import numpy as np

MPA_TO_MODEL = 150.0  # 1 MPa = 150 model stress units (SPEC.md section 1)

SERIES = ("time", "step", "mu", "shear_stress", "normal_stress", "kinetic_energy",
          "slip_stick_ratio", "slipping", "sticking", "contacts", "thickness", "drive_x", "drive_y",
          "kinetic_energy_bulk")  # the last: run files of format version 3 on

GROUPS = {0: "gouge", 1: "substrate_hcp", 2: "substrate_roughness", 3: "driver_hcp",
          4: "driver_roughness"}


class BadInput(Exception):
    """The folder or the database is missing or unreadable (exit code 2)."""


def _rows(con, sql, args=()):
    cur = con.execute(sql, args)
    names = [d[0] for d in cur.description]
    return [dict(zip(names, r)) for r in cur.fetchall()]


class Campaign:
    """The database of one campaign folder, read once into plain dicts."""

    def __init__(self, folder):
        self.folder = os.path.abspath(folder)
        if not os.path.isdir(self.folder):
            raise BadInput("%s: no such campaign folder" % folder)
        self.db_path = os.path.join(self.folder, "campaign.db")
        if not os.path.isfile(self.db_path):
            raise BadInput("%s: no campaign database (expected campaign.db in the folder)"
                           % self.db_path)
        try:
            # read-only, so a report never takes a write lock from the running orchestrator
            con = sqlite3.connect("file:%s?mode=ro" % self.db_path, uri=True, timeout=30)
            try:
                self.campaigns = _rows(con, "SELECT id, name, spec_hash, spec_json, created FROM campaigns")
                self.runs = _rows(con, "SELECT * FROM runs")
                self.fork_points = _rows(con, "SELECT * FROM fork_points")
                self.measures = _rows(con, "SELECT * FROM measures")
            finally:
                con.close()
        except sqlite3.Error as e:
            raise BadInput("%s: not a readable gouge campaign database (%s)" % (self.db_path, e))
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
        if not run.get("output"):
            return None
        p = run["output"]
        return p if os.path.isabs(p) else os.path.join(self.folder, p)

    def _open(self, run):
        import h5py
        path = self.output_path(run)
        if path is None:
            self._problem(run, "has no output file recorded")
            return None
        if not os.path.isfile(path):
            self._problem(run, "output %s does not exist" % os.path.relpath(path, self.folder))
            return None
        try:
            return h5py.File(path, "r")
        except (OSError, IOError) as e:
            self._problem(run, "output %s does not open (%s)"
                          % (os.path.relpath(path, self.folder), e))
            return None

    def _problem(self, run, what):
        line = "run %s (%s, %g MPa) %s" % (run["id"][:12], run["kind"], run["pressure_mpa"], what)
        if line not in self.problems:
            self.problems.append(line)

    def series(self, run):
        """{name: float array} for every name in SERIES (NaN-filled if absent), or None when the
        run has no readable file or no /series/time. Cached per run."""
        if run is None:
            return None
        if run["id"] in self._series_cache:
            return self._series_cache[run["id"]]
        out = None
        f = self._open(run)
        if f is not None:
            try:
                with f:
                    g = f.get("series")
                    if g is None or "time" not in g:
                        self._problem(run, "output has no /series/time")
                    else:
                        t = np.asarray(g["time"][()], dtype=float).ravel()
                        out = {"time": t}
                        for name in SERIES[1:]:
                            if name in g:
                                a = np.asarray(g[name][()], dtype=float).ravel()
                                if a.size != t.size:
                                    self._problem(run, "series %s has %d samples, time has %d"
                                                  % (name, a.size, t.size))
                                    a = np.full(t.size, np.nan)
                            else:
                                a = np.full(t.size, np.nan)
                            out[name] = a
            except (OSError, IOError, KeyError, ValueError) as e:
                self._problem(run, "output series unreadable (%s)" % e)
                out = None
        self._series_cache[run["id"]] = out
        return out

    def state(self, run):
        """(radius, group) arrays of the final state, or None."""
        f = self._open(run)
        if f is None:
            return None
        try:
            with f:
                if "state" not in f or "radius" not in f["state"] or "group" not in f["state"]:
                    self._problem(run, "output has no /state/radius and /state/group")
                    return None
                radius = np.asarray(f["state/radius"][()], dtype=float).ravel()
                group = np.asarray(f["state/group"][()]).astype(int).ravel()
                if radius.size != group.size:
                    self._problem(run, "/state/radius and /state/group differ in length")
                    return None
                return radius, group
        except (OSError, IOError, KeyError, ValueError) as e:
            self._problem(run, "output state unreadable (%s)" % e)
            return None

    def scene(self, run):
        """The /scene JSON of a run file as a dict, or None."""
        f = self._open(run)
        if f is None:
            return None
        try:
            with f:
                if "scene" not in f:
                    return None
                raw = np.asarray(f["scene"][()], dtype=np.uint8).tobytes()
                return json.loads(raw.decode("utf-8"))
        except (OSError, IOError, ValueError) as e:
            self._problem(run, "output /scene unreadable (%s)" % e)
            return None
