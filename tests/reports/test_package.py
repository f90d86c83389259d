#!/usr/bin/env python3
"""Tests of the Python package gouge (python/gouge) on a real campaign folder and on bad input.

Run: /usr/bin/python3 tests/reports/test_package.py CAMPAIGN_FOLDER   (ctest: the smoke campaign
the install test leaves; GOUGE_CAMPAIGN names the `campaign` to ask). Exits non-zero on failure.
"""
import json
import os
import re
import sqlite3
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import gouge  # noqa: E402

FOLDER = None  # set from argv


def cli_rows(table):
    out = subprocess.run([gouge.campaign_binary(), "query", FOLDER, table, "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


class Tables(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.c = gouge.Campaign(FOLDER)

    def test_runs_lead_with_the_agreed_columns(self):
        runs = self.c.runs()
        self.assertEqual(list(runs.columns[:12]),
                         ["id", "kind", "pressure_mpa", "vibration_index", "t_prime", "amplitude",
                          "twin", "parent", "state", "steps", "particles", "output"])
        self.assertLessEqual({"reference", "perturbed"}, set(runs["kind"]))
        self.assertTrue((runs["state"] == "done").all(), runs[["id", "state"]])
        self.assertEqual({len(i) for i in runs["id"]}, {32})  # full ids, not the CLI's 12

    def test_measures_carry_their_runs_conditions(self):
        m = self.c.measures()
        for col in ("run_id", "pressure_mpa", "vibration_index", "t_prime", "amplitude", "twin",
                    "friction_drop", "energy_release"):
            self.assertIn(col, m.columns)
        perturbed = self.c.runs().query("kind == 'perturbed'")
        self.assertEqual(len(m), len(perturbed))
        self.assertTrue((m["pressure_mpa"] == 40).all())

    def test_fork_points_one_per_vibration_time(self):
        self.assertEqual(sorted(self.c.fork_points()["vibration_index"]), [0, 1])

    def test_the_computed_tables_are_the_cli_rows(self):
        for table, frame in (("thresholds", self.c.thresholds()),
                             ("friction-drops", self.c.friction_drops()),
                             ("clock-advance", self.c.clock_advance())):
            rows = cli_rows(table)
            self.assertEqual(len(frame), len(rows), table)
            if rows:
                self.assertEqual(set(frame.columns), set(rows[0].keys()), table)
        t = self.c.thresholds()
        self.assertEqual(list(t.columns[:4]),
                         ["pressure_mpa", "vibration_index", "t_prime", "measure"])
        self.assertEqual(set(t["measure"]), {"friction_deficit", "energy_release"})
        self.assertEqual(len(self.c.thresholds(pressure=4)), 0)

    def test_the_readings_are_the_cli_rows(self):
        for table, frame in (("mu-readings", self.c.mu_readings()),
                             ("rs-groups", self.c.rs_groups()),
                             ("energy-exponents", self.c.energy_exponents())):
            rows = cli_rows(table)
            self.assertEqual(len(frame), len(rows), table)
            self.assertGreater(len(rows), 0, table)
            self.assertEqual(set(frame.columns), set(rows[0].keys()), table)
        mu = self.c.mu_readings().set_index(["phase", "reading"])
        self.assertEqual(set(mu.index.get_level_values("reading")),
                         {"driver", "mean_normal", "sum_normal", "substrate"})
        # dividing by both normal stresses added halves the reading over their mean, sample by
        # sample
        self.assertAlmostEqual(mu.loc[("steady", "sum_normal"), "mean"],
                               0.5 * mu.loc[("steady", "mean_normal"), "mean"], places=12)
        self.assertEqual(mu.loc[("steady", "sum_normal"), "supported"], 0)
        # the tables the query filled, as records of a folder read again
        again = gouge.Campaign(FOLDER)
        self.assertEqual(len(again.records("mu_readings")), 8)
        perturbed = self.c.runs().query("kind == 'perturbed'")
        self.assertEqual(len(again.records("rs_group_readings")), 5 * len(perturbed))
        self.assertEqual(len(again.records("energy_readings")), 24 * len(perturbed))

    def test_a_reference_series_and_state(self):
        r = self.c.reference(40)
        self.assertEqual(r.row["kind"], "reference")
        s = r.series()
        for col in ("time", "mu", "shear_stress", "normal_stress", "kinetic_energy",
                    "slip_stick_ratio", "thickness"):
            self.assertIn(col, s.columns)
        self.assertGreater(len(s), 10)
        self.assertTrue((s["time"].diff().dropna() > 0).all())
        st = r.state()
        n = st["radius"].size
        self.assertGreater(n, 0)
        for name in ("id", "position", "velocity", "group"):
            self.assertIn(name, st)
            self.assertIn(n, st[name].shape)
        self.assertIsInstance(r.scene(), dict)

    def test_a_run_by_its_short_id(self):
        full = self.c.runs()["id"][0]
        self.assertEqual(self.c.run(full[:12]).id, full)

    def test_the_stress_unit_mirrors_the_cxx(self):
        with open(os.path.join(ROOT, "solver", "scene", "paper_parameters.hpp")) as f:
            m = re.search(r"constexpr double mpa = ([0-9.eE+-]+);", f.read())
        self.assertIsNotNone(m, "solver/scene/paper_parameters.hpp: no `constexpr double mpa`")
        self.assertEqual(float(m.group(1)), gouge.MPA_TO_MODEL)


class BadInput(unittest.TestCase):
    def one_line(self, fn, *names):
        with self.assertRaises(gouge.BadInput) as e:
            fn()
        text = str(e.exception)
        self.assertEqual(len(text.splitlines()), 1, text)
        for n in names:
            self.assertIn(n, text)
        return text

    def test_a_missing_folder(self):
        self.one_line(lambda: gouge.Campaign("/nonexistent/campaign"), "/nonexistent/campaign",
                      "no such campaign folder")

    def test_a_folder_that_is_not_a_campaign(self):
        with tempfile.TemporaryDirectory() as d:
            self.one_line(lambda: gouge.Campaign(d), d, "campaign.db")
            with open(os.path.join(d, "campaign.db"), "w") as f:
                f.write("not sqlite\n")
            self.one_line(lambda: gouge.Campaign(d), os.path.join(d, "campaign.db"))

    def test_an_empty_database(self):
        with tempfile.TemporaryDirectory() as d:
            sqlite3.connect(os.path.join(d, "campaign.db")).close()
            self.one_line(lambda: gouge.Campaign(d), "campaign.db")

    def test_unknown_runs_and_missing_run_files(self):
        c = gouge.Campaign(FOLDER)
        self.one_line(lambda: c.run("nosuchrun"), "nosuchrun")
        self.one_line(lambda: c.reference(7), "7 MPa")
        r = gouge.run_file("/nonexistent/run.h5")
        self.one_line(r.series, "/nonexistent/run.h5")
        self.one_line(lambda: c.records("nosuchtable"), "no table 'nosuchtable'")

    def test_a_campaign_program_that_is_not_there(self):
        old = os.environ.get("GOUGE_CAMPAIGN")
        os.environ["GOUGE_CAMPAIGN"] = "/nonexistent/campaign"
        try:
            c = gouge.Campaign(FOLDER)
            self.one_line(c.thresholds, "GOUGE_CAMPAIGN=/nonexistent/campaign")
        finally:
            if old is None:
                del os.environ["GOUGE_CAMPAIGN"]
            else:
                os.environ["GOUGE_CAMPAIGN"] = old


class OneReader(unittest.TestCase):
    def test_no_sql_in_python_outside_the_package(self):
        sql = re.compile(r"\b(SELECT|INSERT INTO|UPDATE \w+ SET|sqlite3)\b")
        found = []
        for top in ("reports", "scripts"):
            for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
                for name in files:
                    if name.endswith(".py"):
                        path = os.path.join(dirpath, name)
                        with open(path) as f:
                            found += ["%s:%d" % (os.path.relpath(path, ROOT), i + 1)
                                      for i, line in enumerate(f) if sql.search(line)]
        self.assertEqual(found, [])


if __name__ == "__main__":
    if len(sys.argv) < 2 or not os.path.isdir(sys.argv[1]):
        sys.stderr.write("usage: test_package.py CAMPAIGN_FOLDER (a finished smoke campaign)\n")
        sys.exit(2)
    FOLDER = os.path.abspath(sys.argv.pop(1))
    unittest.main()
