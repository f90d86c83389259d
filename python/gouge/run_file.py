"""One run of a campaign and its HDF5 run file (/series, /state, /scene), read through h5py."""
import json
import os

import numpy as np

from gouge.errors import RunFileError

# The series a run file holds (kinetic_energy_bulk from run-file format version 3 on, the
# substrate's stresses, the gouge thickness and the per-group slip/stick ratios from version 5).
SERIES = ("time", "step", "mu", "shear_stress", "normal_stress", "kinetic_energy",
          "slip_stick_ratio", "slipping", "sticking", "contacts", "thickness", "drive_x", "drive_y",
          "kinetic_energy_bulk", "substrate_shear_stress", "substrate_normal_stress",
          "gouge_thickness", "slip_stick_ratio_gouge_gouge", "slip_stick_ratio_gouge_hcp",
          "slip_stick_ratio_gouge_roughness", "slip_stick_ratio_gouge_block")

# /state/group: what each particle belongs to.
GROUPS = {0: "gouge", 1: "substrate_hcp", 2: "substrate_roughness", 3: "driver_hcp",
          4: "driver_roughness"}


class Run:
    """A run: `row` is its row of the runs table (a dict, NULL as None); `path` its run file (None
    if none is recorded). Readers raise RunFileError naming the file."""

    def __init__(self, folder, row):
        self.folder = folder
        self.row = dict(row)
        self.id = row["id"]
        out = row.get("output")
        self.path = None if not out else (out if os.path.isabs(out) else os.path.join(folder, out))
        self.problems = []  # one line per series left out of series() (its length differs)

    @classmethod
    def from_file(cls, path):
        """A Run for a lone run file (written by `dem`, outside any campaign)."""
        path = os.path.abspath(path)
        return cls(os.path.dirname(path), {"id": os.path.basename(path), "kind": "file",
                                           "pressure_mpa": None, "output": path})

    def __repr__(self):
        return "Run(%s, %s, %g MPa)" % (self.id[:12], self.row.get("kind"),
                                         self.row.get("pressure_mpa") or float("nan"))

    def _name(self):
        return os.path.relpath(self.path, self.folder) if self.path else "run %s" % self.id[:12]

    def open(self):
        """The run file as an open h5py.File (read-only); use it in a `with`."""
        import h5py
        if self.path is None:
            raise RunFileError("run %s (%s): has no output file recorded"
                               % (self.id[:12], self.row.get("kind")))
        if not os.path.isfile(self.path):
            raise RunFileError("%s: no such run file" % self.path)
        try:
            return h5py.File(self.path, "r")
        except OSError as e:
            raise RunFileError("%s: not a readable HDF5 run file (%s)" % (self.path, e))

    def series_arrays(self):
        """{name: float array} of every 1-D dataset in /series with as many samples as
        /series/time; the others are left out with a line in `problems`."""
        try:
            with self.open() as f:
                g = f.get("series")
                if g is None or "time" not in g:
                    raise RunFileError("%s: /series/time is missing" % self.path)
                t = np.asarray(g["time"][()], dtype=float).ravel()
                out = {"time": t}
                for name in g:
                    if name == "time" or not hasattr(g[name], "shape"):
                        continue
                    a = np.asarray(g[name][()], dtype=float).ravel()
                    if a.size != t.size:
                        self.problems.append("%s: /series/%s has %d samples, time has %d"
                                             % (self._name(), name, a.size, t.size))
                        continue
                    out[name] = a
                return out
        except (OSError, KeyError, ValueError, TypeError) as e:
            raise RunFileError("%s: /series unreadable (%s)" % (self.path, e))

    def series(self):
        """The time series as a DataFrame, one row per sample, one column per series (model
        units; time in t0, stresses in model stress units)."""
        import pandas as pd
        arrays = self.series_arrays()
        order = [n for n in SERIES if n in arrays] + sorted(n for n in arrays if n not in SERIES)
        return pd.DataFrame({n: arrays[n] for n in order})

    def state(self):
        """{name: numpy array} of the final particle state (/state: id, position, velocity,
        radius, group, ...), arrays as stored (positions 3 x N or N x 3 as the file has them)."""
        try:
            with self.open() as f:
                g = f.get("state")
                if g is None:
                    raise RunFileError("%s: /state is missing" % self.path)
                return {name: np.asarray(g[name][()]) for name in g if hasattr(g[name], "shape")}
        except (OSError, KeyError, ValueError, TypeError) as e:
            raise RunFileError("%s: /state unreadable (%s)" % (self.path, e))

    def scene(self):
        """The scene the run was made from (/scene, JSON) as a dict; None if the file has none."""
        try:
            with self.open() as f:
                if "scene" not in f:
                    return None
                raw = np.asarray(f["scene"][()], dtype=np.uint8).tobytes()
                return json.loads(raw.decode("utf-8"))
        except (OSError, ValueError, TypeError) as e:
            raise RunFileError("%s: /scene unreadable (%s)" % (self.path, e))
