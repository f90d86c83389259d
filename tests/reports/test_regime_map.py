#!/usr/bin/env python3
"""Tests of the regime map (reports/regime_map.py, drawn by make_report.py) on a synthetic folder.

Run: python3 tests/reports/test_regime_map.py     (from anywhere; a few seconds)
Builds, in a temporary folder, a campaign database of schema 4 (db/migrations/*.sql) for a study
of references only: 2 pressures x 3 speeds with a row each in the regimes table, no run files.
Checks that make_report.py draws regime_map.png/.svg and writes regime_map.csv with every cell
and the paper's two points, and that an ordinary study (with amplitudes) gets no map. Prints
"N passed, M failed" as its last line and exits non-zero on any failure.
"""
import csv
import glob
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from reports import interpreter  # noqa: E402

interpreter.ensure("test_regime_map.py")

MIGRATIONS = sorted(glob.glob(os.path.join(ROOT, "db", "migrations", "*.sql")))
MAKE_REPORT = os.path.join(ROOT, "reports", "make_report.py")
CELLS = [  # pressure, V, class, borderline
    (4.0, 0.001, "transitional", 0), (4.0, 0.004, "steady sliding", 1),
    (4.0, 0.04, "steady sliding", 0), (40.0, 0.001, "stick-slip", 0),
    (40.0, 0.004, "stick-slip", 1), (40.0, 0.04, "transitional", 0),
]


def make_folder(folder, references_only=True):
    os.makedirs(folder)
    con = sqlite3.connect(os.path.join(folder, "campaign.db"))
    for k, path in enumerate(MIGRATIONS):
        with open(path) as f:
            con.executescript(f.read())
        if k > 0:
            con.execute("UPDATE schema_version SET version = ?", (k + 1,))
    spec = {"name": "map", "pressures_MPa": [4, 40], "shear": {"velocities": [0.001, 0.004, 0.04]}}
    if not references_only:
        spec.update({"amplitudes": [1e-6], "vibration_times": {"times": [1.0]}})
    con.execute("INSERT INTO campaigns (id, name, file, spec_hash, spec_json, created) "
                "VALUES (1, 'map', 'map.json', 'h', ?, 0)", (json.dumps(spec),))
    for i, (p, v, cls, border) in enumerate(CELLS):
        con.execute("INSERT OR IGNORE INTO runs (id, campaign_id, kind, pressure_mpa, state, "
                    "params_json) VALUES (?, 1, 'consolidate', ?, 'done', '{}')", ("c%g" % p, p))
        ref = "r%d" % i
        con.execute("INSERT INTO runs (id, campaign_id, kind, pressure_mpa, parent, state, "
                    "params_json, velocity) VALUES (?, 1, 'reference', ?, ?, 'done', '{}', ?)",
                    (ref, p, "c%g" % p, v))
        con.execute("INSERT INTO regimes (reference_id, drive_distance, window_begin, window_end, "
                    "slips, slip_rate, slip_rate_se, k_jump, k_jump_log_se, mu_p5, mu_p50, mu_p95, "
                    "mu_spread_se, sigma_p5_mpa, sigma_p95_mpa, class, borderline, "
                    "borderline_rules) VALUES (?, 0.25, 1, 2, 10, 80, 25, 150, 0.1, 0.4, 0.42, "
                    "0.45, 0.002, ?, ?, ?, ?, ?)",
                    (ref, p * 0.995, p * 1.005, cls, border, "slip_rate" if border else None))
    con.commit()
    con.close()


def run_report(folder):
    return subprocess.run([sys.executable, MAKE_REPORT, folder], capture_output=True, text=True,
                          timeout=120)


class RegimeMapOfAStudyOfReferencesOnly(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gouge_regime_map_")
        cls.folder = os.path.join(cls.tmp, "map")
        make_folder(cls.folder)
        cls.result = run_report(cls.folder)
        cls.report = os.path.join(cls.folder, "report")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_report_succeeds(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)

    def test_the_map_is_drawn_with_its_csv(self):
        for name in ("regime_map.png", "regime_map.svg", "regime_map.csv"):
            self.assertTrue(os.path.isfile(os.path.join(self.report, name)), name)
        with open(os.path.join(self.report, "summary.json")) as f:
            figures = json.load(f)["figures"]
        drawn = [v for k, v in figures.items() if k.startswith("Regime map")]
        self.assertEqual(len(drawn), 1)
        self.assertIn("regime_map.png", drawn[0])

    def test_the_csv_holds_every_cell_and_the_papers_two_points(self):
        with open(os.path.join(self.report, "regime_map.csv")) as f:
            rows = list(csv.DictReader(f))
        ours = [r for r in rows if r["source"] == "this study"]
        paper = [r for r in rows if r["source"] == "paper"]
        self.assertEqual(len(ours), len(CELLS))
        got = {(float(r["pressure_mpa"]), float(r["velocity"])): (r["class"], r["borderline"])
               for r in ours}
        for p, v, cls, border in CELLS:
            self.assertEqual(got[(p, v)], (cls, str(border)))
        self.assertEqual({(float(r["pressure_mpa"]), r["class"]) for r in paper},
                         {(4.0, "steady sliding"), (40.0, "stick-slip")})

    def test_the_caption_names_the_cells_and_the_distance(self):
        with open(os.path.join(self.report, "index.html"), encoding="utf-8") as f:
            page = f.read()
        self.assertIn("Regime map — 6 cells", page)
        self.assertIn("0.25 L0 of drive", page)


class NoMapForAnOrdinaryStudy(unittest.TestCase):
    def test_a_study_with_amplitudes_has_no_map(self):
        tmp = tempfile.mkdtemp(prefix="gouge_regime_map_ordinary_")
        try:
            folder = os.path.join(tmp, "ordinary")
            make_folder(folder, references_only=False)
            r = run_report(folder)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(folder, "report", "regime_map.png")))
            with open(os.path.join(folder, "report", "summary.json")) as f:
                figures = json.load(f)["figures"]
            self.assertFalse([k for k in figures if k.startswith("Regime map")])
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


class ThePagesDataFromSeveralStudies(unittest.TestCase):
    """reports/regime_map_docs.py: the three-packing rule, and the page's files from regime_map
    CSV files (the form a grid's earlier part is kept in)."""

    def test_the_class_of_three_packings_is_the_majoritys(self):
        from reports.regime_map_docs import three_packings
        self.assertEqual(three_packings(["stick-slip"] * 3), ("stick-slip", False))
        self.assertEqual(three_packings(["stick-slip", "transitional", "stick-slip"]),
                         ("stick-slip", True))
        self.assertEqual(three_packings(["transitional", "stick-slip", "transitional"]),
                         ("transitional", True))
        self.assertEqual(three_packings(["stick-slip", "steady sliding", "transitional"]),
                         ("transitional", True))

    def test_the_boundary_is_where_every_higher_cell_stick_slips(self):
        from reports.regime_map_docs import boundary, describe_boundary

        def cells(*classes):
            return [{"pressure_mpa": p, "class": c} for p, c in zip((4.0, 10.0, 20.0), classes)]
        self.assertEqual(boundary(cells("transitional", "transitional", "stick-slip")),
                         (10.0, 20.0, True))
        self.assertEqual(boundary(cells("stick-slip", "stick-slip", "stick-slip")),
                         (None, 4.0, True))
        self.assertEqual(boundary(cells("transitional", "steady sliding", "transitional")),
                         (20.0, None, True))
        self.assertEqual(boundary(cells("stick-slip", "transitional", "stick-slip")),
                         (10.0, 20.0, False))
        self.assertEqual(describe_boundary((10.0, 20.0, True)), "between 10 and 20 MPa")
        self.assertEqual(describe_boundary((None, 4.0, True)), "at or below 4 MPa")
        self.assertEqual(describe_boundary((20.0, None, True)), "above 20 MPa")

    def test_a_choice_that_turns_the_lower_cell_to_stick_slip_moves_the_boundary(self):
        from reports.regime_map_docs import compare_choices

        def cell(p, cls):
            return {"pressure_mpa": p, "velocity": 0.004, "class": cls, "slips": 4.0,
                    "borderline": False, "mu_p5": 0.40, "mu_p95": 0.43}
        mapped = {(10.0, 0.004): cell(10.0, "transitional"), (20.0, 0.004): cell(20.0, "stick-slip")}
        same = [cell(10.0, "transitional"), cell(20.0, "stick-slip")]
        lower = [cell(10.0, "stick-slip"), cell(20.0, "stick-slip")]
        rows = compare_choices([("same", same), ("lower", lower)], mapped)
        by = {(r["choice"], r["pressure_mpa"]): r for r in rows}
        self.assertEqual(by[("same", 10.0)]["moved"], 0)
        self.assertEqual(by[("lower", 10.0)]["moved"], 1)
        self.assertEqual(by[("lower", 10.0)]["boundary"], "at or below 10 MPa")
        self.assertEqual(by[("lower", 10.0)]["map_boundary"], "between 10 and 20 MPa")
        self.assertEqual(by[("lower", 10.0)]["map_class"], "transitional")
        self.assertAlmostEqual(by[("same", 20.0)]["mu_spread"], 0.03)
        with self.assertRaises(SystemExit):
            compare_choices([("off the map", [cell(80.0, "stick-slip")])], mapped)

    def test_the_page_files_hold_every_source_and_the_repeats_table(self):
        from reports import regime_map
        from reports.regime_map_docs import main as page
        tmp = tempfile.mkdtemp(prefix="gouge_regime_docs_")
        try:
            def cells_csv(name, cells):
                rows = [{"pressure_mpa": p, "velocity": v, "drive_distance": 0.25, "slips": 3,
                         "k_jump": 150.0, "class": c, "borderline": b, "borderline_rules":
                         "k_jump" if b else ""} for p, v, c, b in cells]
                text = regime_map.table_csv(rows)
                path = os.path.join(tmp, name)
                with open(path, "w") as f:
                    f.write(text)
                return path
            grid = cells_csv("grid.csv", CELLS)
            seed2 = cells_csv("seed2.csv", [(40.0, 0.004, "transitional", 0)])
            seed3 = cells_csv("seed3.csv", [(40.0, 0.004, "transitional", 0)])
            paper = cells_csv("paper.csv", [(40.0, 0.01, "stick-slip", 1)])
            paper_2 = cells_csv("paper_2.csv", [(40.0, 0.01, "transitional", 0)])
            paper_3 = cells_csv("paper_3.csv", [(40.0, 0.01, "stick-slip", 0)])
            damped = cells_csv("damped.csv", [(4.0, 0.004, "stick-slip", 0)])
            damped_40 = cells_csv("damped_40.csv", [(40.0, 0.004, "stick-slip", 0)])
            damped_4_seed2 = cells_csv("damped_4_seed2.csv", [(4.0, 0.004, "transitional", 0)])
            damped_4_seed3 = cells_csv("damped_4_seed3.csv", [(4.0, 0.004, "transitional", 0)])
            out = os.path.join(tmp, "out")
            page(["--out", out, "--grid", grid, "--repeat", "2=" + seed2, "--repeat",
                  "3=" + seed3, "--paper-size", paper, "--paper-repeat", "2=" + paper_2,
                  "--paper-repeat", "3=" + paper_3, "--choice", "damped=" + damped, "--choice",
                  "damped=" + damped_40,  # one choice in two folders
                  "--choice-repeat", "damped:2=" + damped_4_seed2,
                  "--choice-repeat", "damped:3=" + damped_4_seed3])
            def rows(name):
                with open(os.path.join(out, name)) as f:
                    return list(csv.DictReader(f))
            grid_rows = rows("regime_map.csv")  # as `campaign report` writes it
            self.assertEqual(len([r for r in grid_rows if r["source"] == "this study"]),
                             len(CELLS))
            self.assertEqual(len([r for r in grid_rows if r["source"] == "paper"]), 2)
            self.assertEqual(sorted(r["source"] for r in rows("repeats.csv")),
                             ["seed 2", "seed 3"])
            self.assertEqual(len(rows("regime_map_paper_size.csv")), 1 + 2)
            self.assertEqual(sorted(r["source"] for r in rows("paper_repeats.csv")),
                             ["seed 2", "seed 3"])
            self.assertEqual([(r["seed_1"], r["seed_2"], r["seed_3"], r["class"])
                              for r in rows("paper_three_packings.csv")],
                             [("stick-slip", "transitional", "stick-slip", "stick-slip")])
            with open(os.path.join(out, "three_packings.csv")) as f:
                table = list(csv.DictReader(f))
            self.assertEqual(len(table), 1)
            self.assertEqual((table[0]["seed_1"], table[0]["class"], table[0]["still_borderline"]),
                             ("stick-slip", "transitional", "1"))
            choice = {float(r["pressure_mpa"]): r for r in rows("choices.csv")}
            # the map's 40 MPa cell is transitional by its three packings, 4 MPa steady sliding
            self.assertEqual((choice[4.0]["map_class"], choice[40.0]["map_class"]),
                             ("steady sliding", "transitional"))
            # the choice's 4 MPa cell is transitional by its three packings (2 to 1)
            self.assertEqual((choice[4.0]["class"], choice[4.0]["borderline"],
                              choice[4.0]["packings"]),
                             ("transitional", "1", "stick-slip / transitional / transitional"))
            self.assertEqual((choice[4.0]["map_boundary"], choice[4.0]["boundary"],
                              choice[4.0]["moved"]), ("above 40 MPa", "between 4 and 40 MPa", "1"))
            self.assertEqual(sorted(r["source"] for r in rows("choice_repeats.csv")),
                             ["seed 2", "seed 3"])
            with self.assertRaises(SystemExit):
                page(["--out", out, "--grid", grid, "--choice-repeat", "undamped:2=" + seed2])
            for name in ("regime_map.png", "regime_map_paper_size.png"):
                self.assertTrue(os.path.getsize(os.path.join(out, name)) > 1000, name)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


def main():
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    failed = len(result.failures) + len(result.errors) + len(result.unexpectedSuccesses)
    passed = result.testsRun - failed - len(result.skipped)
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and result.testsRun > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
