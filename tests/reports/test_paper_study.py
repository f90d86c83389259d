#!/usr/bin/env python3
"""Tests of reports/paper_study.py on the synthetic campaign folders of test_reports.py.

Run: python3 tests/reports/test_paper_study.py     (from anywhere; about 10 s)
Prints "N passed, M failed" as its last line and exits non-zero on any failure.
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reports import interpreter  # noqa: E402

interpreter.ensure("test_paper_study.py")

import csv  # noqa: E402
import json  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import tempfile  # noqa: E402
import unittest  # noqa: E402

from reports import paper_causes, paper_study  # noqa: E402
from test_reports import make_campaign  # noqa: E402

PAPER_STUDY = os.path.join(ROOT, "reports", "paper_study.py")


def publish(folder, out):
    return subprocess.run([sys.executable, PAPER_STUDY, folder, "--out", out],
                          capture_output=True, text=True, timeout=120)


class Published(unittest.TestCase):
    """The synthetic full campaign (E = c dtau^2, drop ~ A^0.9 x the level, clock advance
    0.05 t0 x A / 1e-5 at 40 MPa against twins of +-1e-3) published."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gouge-paper-study-test-")
        cls.dir = os.path.join(cls.tmp, "full")
        cls.info = make_campaign(cls.dir, exponent=2.0)
        cls.out = os.path.join(cls.tmp, "published")
        cls.proc = publish(cls.dir, cls.out)
        sj = os.path.join(cls.out, "summary.json")
        cls.summary = json.load(open(sj)) if os.path.exists(sj) else {}
        cls.items = {s["topic"]: s for s in cls.summary.get("study", {}).get("statements", [])}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_code_and_files(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        for name in ("README.md", "drops.csv", "summary.json", "index.html",
                     "fig6_drop_vs_amplitude.png"):
            self.assertTrue(os.path.isfile(os.path.join(self.out, name)), name)
        self.assertEqual([f for f in os.listdir(self.out) if ".tmp" in f], [])

    def test_drop_table_has_every_measured_run(self):
        with open(os.path.join(self.out, "drops.csv")) as f:
            rows = list(csv.DictReader(f))
        n = len(self.info["events"]) + len(self.info["controls"])
        self.assertEqual(len(rows), n)
        self.assertEqual(list(rows[0]), paper_study.DROP_COLUMNS)
        amps = {float(r["amplitude"]) for r in rows}
        self.assertEqual(amps, {0.0, 1e-7, 1e-6, 1e-5, 4e-5})

    def test_statements_judged_by_their_rules(self):
        it = self.items
        self.assertEqual(it["E ∝ Δτ² (all pressures)"]["verdict"], "agrees")
        self.assertEqual(it["friction drop grows with A at 4 MPa"]["verdict"], "agrees")
        self.assertEqual(it["friction drop grows with A at 40 MPa"]["verdict"], "agrees")
        self.assertEqual(it["friction drop grows with the shear-stress level at 40 MPa"]
                         ["verdict"], "agrees")
        self.assertEqual(it["μ level at 4 MPa"]["verdict"], "agrees")  # 0.25 +- 0.04
        self.assertEqual(it["clock advance at 40 MPa"]["verdict"], "agrees")
        for s in it.values():
            self.assertIn(s["verdict"], ("agrees", "differs", "—"))
            self.assertTrue(s["rule"] and s["ours"] and s["paper"], s)

    def test_page_lists_every_statement_and_the_cost(self):
        page = open(os.path.join(self.out, "README.md"), encoding="utf-8").read()
        for topic in self.items:
            self.assertIn("| %s |" % topic, page)
        self.assertIn("wall time with a run in progress", page)
        self.assertIn("no `--log`", page)
        self.assertIn("![Fig. 6](fig6_drop_vs_amplitude.png)", page)

    def test_a_note_ends_the_page_and_a_missing_one_is_bad_input(self):
        note = os.path.join(self.tmp, "note.md")
        with open(note, "w") as f:
            f.write("Resumed twice; the machine was shared.\n")
        out = os.path.join(self.tmp, "with_note")
        p = subprocess.run([sys.executable, PAPER_STUDY, self.dir, "--out", out, "--note", note],
                           capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        page = open(os.path.join(out, "README.md"), encoding="utf-8").read()
        self.assertTrue(page.rstrip().endswith("Resumed twice; the machine was shared."), page)
        self.assertIn("## How this run was made", page)
        bad = subprocess.run([sys.executable, PAPER_STUDY, self.dir, "--out", out, "--note",
                              os.path.join(self.tmp, "none.md")],
                             capture_output=True, text=True, timeout=120)
        self.assertEqual(bad.returncode, 2)
        self.assertIn("none.md", bad.stderr)

    def test_missing_folder_exit_2(self):
        p = publish(os.path.join(self.tmp, "nope"), os.path.join(self.tmp, "o"))
        self.assertEqual(p.returncode, 2)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)
        self.assertIn("nope", p.stderr)


class Pieces(unittest.TestCase):
    def test_busy_seconds_is_the_union_of_run_intervals(self):
        runs = [{"started": 0.0, "finished": 10.0}, {"started": 5.0, "finished": 20.0},
                {"started": 6.0, "finished": 8.0}, {"started": 30.0, "finished": 40.0},
                {"started": 50.0, "finished": None}]
        self.assertEqual(paper_study.busy_seconds(runs), 30.0)

    def test_log_seconds_sums_the_last_progress_of_every_invocation(self):
        with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
            f.write("[info] campaign paper in /x (2 local job(s) x 1 thread(s))\n"
                    "[progress] 0/3 runs done, 2 running, 0 failed, 10 s\n"
                    "[progress] 1/3 runs done, 2 running, 0 failed, 120 s\n"
                    "[info] campaign paper in /x (2 local job(s) x 1 thread(s))\n"
                    "[info] start abc\n"
                    "[progress] 1/3 runs done, 2 running, 0 failed, 30 s\n"
                    "[info] stopped by SIGTERM: ...\n"
                    "[info] campaign paper in /x (2 local job(s) x 1 thread(s))\n"
                    "[progress] 3/3 runs done, 0 running, 0 failed, 7 s\n")
        try:
            self.assertEqual(paper_study.log_seconds(f.name), (157.0, 3))
        finally:
            os.unlink(f.name)
        with self.assertRaises(paper_study.BadInput):
            paper_study.log_seconds("/nonexistent/campaign.log")

    def test_a_resumed_reference_counts_its_whole_shear_and_forks_their_catch_up(self):
        import numpy as np

        class Fake:
            campaigns = [{"spec_json": json.dumps({"shear": {"checkpoint_every": 5.0,
                                                             "fork_checkpoint_every": 0.5}})}]
            runs = [{"id": "c", "kind": "consolidate", "state": "done", "steps": 100,
                     "particles": 10, "parent": None},
                    {"id": "r", "kind": "reference", "state": "done", "steps": 7,  # last attempt
                     "particles": 10, "parent": "c"}]
            fork_points = [{"reference_id": "r", "fork_time": 3.75},
                           {"reference_id": "r", "fork_time": 5.0}]

            def series(self, run):
                t0, t1 = {"c": (0.0, 2.0), "r": (2.0, 12.0)}[run["id"]]
                return {"time": np.array([t0, t1]), "step": np.array([t0, t1]) / 0.01}

        study = paper_study.cost(Fake())
        # 100 consolidation steps + 1000 shear steps (not 7) + catch-up 0.25 / 0.01 = 25 and 0
        self.assertAlmostEqual(study["particle_steps"], (100 + 1000 + 25) * 10)

    def test_rank_correlation(self):
        self.assertAlmostEqual(paper_study.rank_correlation([1, 2, 3, 4], [1, 5, 7, 9]), 1.0)
        self.assertAlmostEqual(paper_study.rank_correlation([1, 2, 3, 4], [9, 7, 5, 1]), -1.0)
        self.assertNotEqual(paper_study.rank_correlation([1, 2], [1, 2]),
                            paper_study.rank_correlation([1, 2], [1, 2]))  # NaN

    def test_twin_floor_and_medians_leave_twins_out(self):
        ev = [{"pressure_mpa": 4.0, "twin": 1, "amplitude": 0.0, "x": 1.0},
              {"pressure_mpa": 4.0, "twin": 2, "amplitude": 0.0, "x": -1.0},
              {"pressure_mpa": 4.0, "twin": None, "amplitude": 1e-6, "x": 5.0},
              {"pressure_mpa": 4.0, "twin": None, "amplitude": 1e-6, "x": 7.0}]
        self.assertEqual(paper_study.twin_floor(ev, 4.0, "x"), 3.0)
        self.assertEqual(paper_study.by_amplitude(ev, 4.0, "x"), {1e-6: 6.0})


def mu_row(p, reading, mean, p5, p95, phase="steady", in_range=0.0):
    return {"pressure_mpa": p, "phase": phase, "reading": reading, "mean": mean, "p5": p5,
            "p95": p95, "in_range": in_range, "t_begin": 1.0, "t_end": 9.0,
            "supported": 0 if reading == "sum_normal" else 1,
            "offered": None if phase != "steady" else
            int(reading != "sum_normal" and 0.1 <= p5 and p95 <= 0.3)}


def energy_row(p, background, threshold, b=1.75, b_err=0.02, selection="all", k="total"):
    return {"pressure_mpa": p, "k_series": k, "background": background, "thickness": "blocks",
            "span": "W", "selection": selection, "n": 40, "b": b, "b_err": b_err, "r2": 0.9,
            "noise_floor": 1e-8, "threshold_amplitude": threshold}


def differs(topic, ours="x"):
    return {"topic": topic, "verdict": "differs", "ours": ours}


class Causes(unittest.TestCase):
    """reports/paper_causes.py on readings whose answer is known."""

    def test_mu_outside_the_range_is_not_reproduced_and_names_the_sum_reading(self):
        readings = {"mu": [mu_row(40.0, "driver", 0.49, 0.47, 0.51),
                           mu_row(40.0, "mean_normal", 0.49, 0.47, 0.51),
                           mu_row(40.0, "sum_normal", 0.245, 0.235, 0.255),
                           mu_row(40.0, "driver", 0.4, 0.09, 0.5, "loading", 0.156)],
                    "rs": [], "energy": []}
        why = paper_causes.causes([differs("μ level at 40 MPa")], readings)
        text = why["μ level at 40 MPa"]
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("0.235–0.255", text)  # the sum reading, named and not offered
        self.assertIn("16 %", text)         # the loading phase's share in 0.1-0.3
        self.assertNotIn("0.4 (", text)      # the loading phase is not a steady reading

    def test_an_offered_mu_reading_is_the_cause(self):
        readings = {"mu": [mu_row(4.0, "substrate", 0.2, 0.15, 0.25)], "rs": [], "energy": []}
        text = paper_causes.causes([differs("μ level at 4 MPa")], readings)["μ level at 4 MPa"]
        self.assertFalse(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("substrate", text)

    def test_threshold_cause_follows_the_papers_background(self):
        agree = {"mu": [], "rs": [], "energy": [energy_row(40.0, "control", 5e-7),
                                                 energy_row(40.0, "steady", 2e-6),
                                                 energy_row(40.0, "before", 5e-7)]}
        text = paper_causes.causes([differs("threshold at 40 MPa")], agree)["threshold at 40 MPa"]
        self.assertIn("1 of its 2 readings", text)
        below = {"mu": [], "rs": [], "energy": [energy_row(40.0, "control", 5e-7),
                                                 energy_row(40.0, "steady", 1e-6)]}
        text = paper_causes.causes([differs("threshold at 40 MPa")], below)["threshold at 40 MPa"]
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)

    def test_exponent_cause_spans_the_readings_above_the_floor(self):
        energy = [energy_row(None, "control", None, 1.70, 0.02, "above_floor"),
                  energy_row(None, "steady", None, 1.80, 0.05, "above_floor"),
                  energy_row(None, "steady", None, 1.2, 0.3, "all")]  # not above the floor
        text = paper_causes.causes([differs("E ∝ Δτ² (all pressures)")],
                                   {"mu": [], "rs": [], "energy": energy})
        text = text["E ∝ Δτ² (all pressures)"]
        self.assertIn("b = 1.70 ± 0.02 (n = 40) to 1.80 ± 0.05 (n = 40)", text)
        self.assertIn("4–15 standard errors", text)  # (2 - 1.8) / 0.05 and (2 - 1.7) / 0.02

    def test_rs_cause_per_group_against_its_floor(self):
        rows = [{"pressure_mpa": 4.0, "contact_group": g, "amplitude": a, "median_excess": m,
                 "noise_floor": f, "above_floor": int(m > f)}
                for g, f in (("all", 0.05), ("gouge_gouge", 0.06))
                for a, m in ((1e-6, 0.02), (6e-6, 0.03), (4e-5, 0.2))]
        text = paper_causes.causes([differs("R_s at 4 MPa")], {"mu": [], "rs": rows,
                                                                "energy": []})["R_s at 4 MPa"]
        self.assertIn("gouge–gouge: median peak excess 0.03–0.2", text)
        self.assertIn("above it from A = 4e-05", text)
        self.assertIn("(0.06–0.06) is at least the mixed count's (0.05)", text)

    def test_regime_cause_reads_the_maps_cell(self):
        cells = [{"source": "this study", "pressure_mpa": p, "velocity": 0.004, "class": c,
                  "slips": n, "drive_distance": 0.25, "k_jump": k, "borderline": False}
                 for p, c, n, k in ((4.0, "transitional", 40, 25.0),
                                    (40.0, "stick-slip", 11, 1274.0))]
        cells += [{"source": "paper", "pressure_mpa": 4.0, "velocity": 0.004,
                   "class": "steady sliding"},
                  {"source": "paper", "pressure_mpa": 40.0, "velocity": 0.004,
                   "class": "stick-slip"}]
        none = {"mu": [], "rs": [], "energy": []}
        text = paper_causes.causes([differs("regime at 4 MPa")], none, cells)["regime at 4 MPa"]
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("is transitional: 40 slips over D = 0.25 L0", text)
        self.assertIn("None of the map's 2 cells", text)  # the paper's points are not cells
        self.assertIn("stick-slip needs σn ≥ 40 MPa", text)
        text = paper_causes.causes([differs("regime at 40 MPa")], none, cells)["regime at 40 MPa"]
        self.assertTrue(text.startswith("The map's cell is stick-slip, as the paper says"), text)

    def test_agreeing_statements_get_no_cause(self):
        why = paper_causes.causes([{"topic": "regime at 40 MPa", "verdict": "agrees"}],
                                  {"mu": [], "rs": [], "energy": []})
        self.assertEqual(why, {})


def main():
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(Published)
    suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(Pieces))
    suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(Causes))
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    failed = len(result.failures) + len(result.errors) + len(result.unexpectedSuccesses)
    print("%d passed, %d failed" % (result.testsRun - failed - len(result.skipped), failed))
    return 0 if failed == 0 and result.testsRun > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
