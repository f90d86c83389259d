"""A campaign folder: FOLDER/campaign.db (read-only, schema db/migrations/*.sql), the run files it
names, and the tables `campaign query` computes from it."""
import os
import sqlite3

from gouge import binary
from gouge.errors import BadInput
from gouge.run_file import Run

_TABLES = {
    "campaigns": "SELECT id, name, spec_hash, spec_json, created FROM campaigns",
    "runs": "SELECT * FROM runs",
    "fork_points": "SELECT * FROM fork_points",
    "measures": "SELECT * FROM measures",
}
# Tables of later schemas: empty in a database from before them (schema 4: regimes; schema 5:
# the readings beside the measures).
_OPTIONAL_TABLES = {
    "regimes": "SELECT r.pressure_mpa, r.velocity, g.* FROM regimes g "
               "JOIN runs r ON r.id = g.reference_id ORDER BY r.pressure_mpa, r.velocity",
    "mu_readings": "SELECT * FROM mu_readings",
    "rs_group_readings": "SELECT * FROM rs_group_readings",
    "energy_readings": "SELECT * FROM energy_readings",
}
_RUN_COLUMNS = ["id", "kind", "pressure_mpa", "vibration_index", "t_prime", "amplitude", "twin",
                "parent", "state", "steps", "particles", "output"]
_RUN_CONDITIONS = ["pressure_mpa", "t_prime", "amplitude", "twin"]
# `campaign query --format json` gives objects with sorted keys: the conditions of a row lead.
_QUERY_LEAD = ["pressure_mpa", "velocity", "vibration_index", "t_prime", "amplitude", "twin",
               "measure",
               "phase", "reading", "contact_group", "k_series", "background", "thickness", "span",
               "selection"]


def _frame(rows, first=()):
    """A DataFrame of rows (dicts), the columns `first` leading (those present)."""
    import pandas as pd
    df = pd.DataFrame(rows)
    lead = [c for c in first if c in df.columns]
    return df[lead + [c for c in df.columns if c not in lead]]


class Campaign:
    """The database of one campaign folder, read once; BadInput (one line) if FOLDER is not one."""

    def __init__(self, folder):
        self.folder = os.path.abspath(folder)
        if not os.path.isdir(self.folder):
            raise BadInput("%s: no such campaign folder" % folder)
        self.db_path = os.path.join(self.folder, "campaign.db")
        if not os.path.isfile(self.db_path):
            raise BadInput("%s: no campaign database (expected campaign.db in the folder)"
                           % self.db_path)
        try:
            # read-only, so a reader never takes a write lock from a running `campaign`
            con = sqlite3.connect("file:%s?mode=ro" % self.db_path, uri=True, timeout=30)
            try:
                self._rows = {name: self._read(con, sql) for name, sql in _TABLES.items()}
                have = {r[0] for r in con.execute("SELECT name FROM sqlite_master")}
                for name, sql in _OPTIONAL_TABLES.items():
                    self._rows[name] = self._read(con, sql) if name in have else []
            finally:
                con.close()
        except sqlite3.Error as e:
            raise BadInput("%s: not a readable gouge campaign database (%s)" % (self.db_path, e))
        self._run_by_id = {r["id"]: r for r in self._rows["runs"]}

    @staticmethod
    def _read(con, sql):
        cur = con.execute(sql)
        names = [d[0] for d in cur.description]
        return [dict(zip(names, r)) for r in cur.fetchall()]

    def records(self, table):
        """The rows of a database table (campaigns, runs, fork_points, measures, regimes, and the readings
        mu_readings, rs_group_readings, energy_readings) as plain dicts, NULL as None: for code
        that wants None rather than pandas' NaN. The readings are as filled when the folder was
        read (`campaign query` fills them; the methods below ask it)."""
        if table not in self._rows:
            raise BadInput("%s: no table '%s' (expected one of %s)"
                           % (self.db_path, table, ", ".join(list(_TABLES) +
                                                             list(_OPTIONAL_TABLES))))
        return [dict(r) for r in self._rows[table]]

    # --- the database's tables ----------------------------------------------------------------
    def runs(self):
        """One row per run: id, kind, pressure_mpa, vibration_index, t_prime, amplitude, twin,
        parent, state, steps, particles, output, then the other columns of the runs table."""
        return _frame(self._rows["runs"], _RUN_COLUMNS)

    def measures(self):
        """One row per measured run: the measures table joined with its run's pressure_mpa,
        vibration_index, t_prime, amplitude and twin."""
        rows = []
        for m in self._rows["measures"]:
            run = self._run_by_id.get(m["run_id"], {})
            row = {"run_id": m["run_id"], "vibration_index": run.get("vibration_index")}
            row.update({k: run.get(k) for k in _RUN_CONDITIONS})
            row.update({k: v for k, v in m.items() if k != "run_id"})
            rows.append(row)
        return _frame(rows)

    def fork_points(self):
        """One row per fork point: reference_id, vibration_index, t_prime, ... (fork_points)."""
        return _frame(self._rows["fork_points"])

    # --- the tables `campaign query` computes -------------------------------------------------
    def query(self, table, pressure=None):
        """The rows of `campaign query FOLDER TABLE --format json` as a DataFrame."""
        return _frame(binary.query(self.folder, table, pressure), _QUERY_LEAD)

    def friction_drops(self, pressure=None):
        return self.query("friction-drops", pressure)

    def energies(self, pressure=None):
        return self.query("energies", pressure)

    def thresholds(self, pressure=None):
        return self.query("thresholds", pressure)

    def clock_advance(self, pressure=None):
        return self.query("clock-advance", pressure)

    def regimes(self):
        """One row per classified reference (the regimes table, schema 4; docs/regime-map):
        pressure_mpa, velocity, drive_distance, slips, slip_rate, ..., class, borderline. Empty
        for a database from before it."""
        return _frame(self._rows["regimes"], ["pressure_mpa", "velocity"])

    def references_only(self):
        """Whether the study has no perturbed runs by design (its campaign names neither
        amplitudes nor vibration_times: a regime map)."""
        import json
        for c in self._rows["campaigns"]:
            spec = json.loads(c["spec_json"] or "{}")
            if "pressures_MPa" in spec and "amplitudes" not in spec and \
                    "vibration_times" not in spec:
                return True
        return False

    # The readings beside the measures (docs/reference/database.md, "Readings"); `campaign query`
    # fills them from the run files first when no campaign is running in the folder.
    def mu_readings(self, pressure=None):
        """Per reference: mu read four ways in the loading phase and the steady state, whether
        the paper's definition supports each and whether it is offered."""
        return self.query("mu-readings", pressure)

    def rs_groups(self, pressure=None):
        """Per pressure, interaction group and amplitude: the median peak excess of R_s over the
        control, and the twins' floor."""
        return self.query("rs-groups", pressure)

    def energy_exponents(self, pressure=None):
        """Per reading of E and selection of events: the exponent b of E ~ dtau^b, its standard
        error, and E's threshold amplitude per pressure."""
        return self.query("energy-exponents", pressure)

    # --- runs -------------------------------------------------------------------------------
    def run(self, run_id):
        """The Run of that id (or of a unique prefix of it, as `campaign query runs` shows)."""
        if run_id in self._run_by_id:
            return Run(self.folder, self._run_by_id[run_id])
        hits = [r for i, r in self._run_by_id.items() if i.startswith(str(run_id))]
        if len(hits) != 1:
            raise BadInput("%s: %s run with id %s" % (self.db_path, "no" if not hits else
                                                      "more than one", run_id))
        return Run(self.folder, hits[0])

    def reference(self, pressure_mpa):
        """The reference run at that confining pressure (MPa); the first by id if several."""
        refs = sorted((r for r in self._rows["runs"] if r["kind"] == "reference"
                       and abs(r["pressure_mpa"] - float(pressure_mpa)) < 1e-9),
                      key=lambda r: r["id"])
        if not refs:
            raise BadInput("%s: no reference run at %g MPa" % (self.db_path, pressure_mpa))
        return Run(self.folder, refs[0])
