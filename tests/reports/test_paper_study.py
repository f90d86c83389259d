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

from reports import paper_causes, paper_readings, paper_study  # noqa: E402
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
    return {"pressure_mpa": p, "velocity": 0.004, "phase": phase, "reading": reading,
            "mean": mean, "p5": p5, "p95": p95, "in_range": in_range, "t_begin": 1.0,
            "t_end": 9.0, "supported": 0 if reading == "sum_normal" else 1,
            "offered": None if phase != "steady" or p5 is None else
            int(reading != "sum_normal" and 0.1 <= p5 and p95 <= 0.3)}


def energy_row(p, background, threshold, b=1.75, b_err=0.02, selection="all", k="total",
               span="W"):
    return {"pressure_mpa": p, "k_series": k, "background": background, "thickness": "blocks",
            "span": span, "selection": selection, "n": 40, "b": b, "b_err": b_err, "r2": 0.9,
            "noise_floor": 1e-8, "threshold_amplitude": threshold}


def rs_rows(p, group, floor, medians):
    return [{"pressure_mpa": p, "contact_group": group, "amplitude": a, "median_excess": m,
             "noise_floor": floor, "above_floor": None if floor is None else int(m > floor)}
            for a, m in medians]


def differs(topic, ours="x", **basis):
    return {"topic": topic, "verdict": "differs", "ours": ours, "basis": basis}


def cause(statement, readings=None, cells=None):
    tables = {"mu": [], "rs": [], "energy": []}
    tables.update(readings or {})
    return paper_causes.causes([statement], tables, cells)[statement["topic"]]


MU40 = dict(kind="mu_level", pressure=40.0, range=[0.1, 0.3])
MU4 = dict(kind="mu_level", pressure=4.0, range=[0.2, 0.3])


class Causes(unittest.TestCase):
    """reports/paper_causes.py on readings whose answer is known."""

    def test_mu_outside_the_range_is_not_reproduced_and_places_each_reading(self):
        mu = [mu_row(40.0, "driver", 0.49, 0.47, 0.51),
              mu_row(40.0, "mean_normal", 0.49, 0.47, 0.51),
              mu_row(40.0, "substrate", None, None, None),  # a run file before version 5
              mu_row(40.0, "sum_normal", 0.245, 0.235, 0.255),
              mu_row(40.0, "driver", 0.4, 0.09, 0.5, "loading", 0.156)]
        text = cause(differs("μ level at 40 MPa", **MU40), {"mu": mu})
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("the driver's own, mean 0.490, lies above 0.3 (p5–p95 0.470–0.510)", text)
        self.assertIn("Without samples (run files older than version 5): substrate", text)
        self.assertIn("sum of both blocks' normal stresses, half the mean's reading by "
                      "arithmetic, lies inside 0.1–0.3 (p5–p95 0.235–0.255)", text)
        self.assertIn("spends 16 % of its samples in 0.1–0.3", text)
        self.assertNotIn("0.400 (", text)  # the loading phase is not a steady reading

    def test_a_reading_in_the_statements_own_range_is_the_cause(self):
        inside_wide = [mu_row(4.0, "substrate", 0.17, 0.15, 0.19)]  # in 0.1-0.3, not 0.2-0.3
        text = cause(differs("μ level at 4 MPa", **MU4), {"mu": inside_wide})
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("lies below 0.2", text)
        inside = [mu_row(4.0, "substrate", 0.25, 0.22, 0.28)]
        text = cause(differs("μ level at 4 MPa", **MU4), {"mu": inside})
        self.assertTrue(text.startswith("Measured cause: the reading the substrate's"), text)

    def test_threshold_cause_follows_the_papers_background(self):
        basis = dict(kind="energy_threshold", pressure=40.0, bound=1e-6)
        agree = [energy_row(40.0, "control", 5e-7), energy_row(40.0, "steady", 2e-6),
                 energy_row(40.0, "before", 5e-7)]
        text = cause(differs("threshold at 40 MPa", **basis), {"energy": agree})
        self.assertTrue(text.startswith("Measured cause: the reading of E"), text)
        self.assertIn("above 1e-06 L0 in 1 of 2 readings", text)
        below = [energy_row(40.0, "control", 5e-7), energy_row(40.0, "steady", 1e-6),
                 energy_row(40.0, "before", None)]  # never above the floor: no threshold
        text = cause(differs("threshold at 40 MPa", **basis), {"energy": below})
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("K_0 before: never above it", text)
        only_today = [energy_row(40.0, "control", 5e-7)]
        text = cause(differs("threshold at 40 MPa", **basis), {"energy": only_today})
        self.assertTrue(text.startswith("Not traced"), text)

    def test_exponent_cause_applies_the_statements_rule(self):
        basis = dict(kind="exponent", pressure=None)
        energy = [energy_row(None, "control", None, 1.70, 0.02, "above_floor"),
                  energy_row(None, "steady", None, 1.75, 0.05, "above_floor", span="W+extension"),
                  energy_row(None, "before", None, 1.70, 0.0, "above_floor"),  # no error bar
                  energy_row(None, "steady", None, 1.2, 0.3, "all")]
        text = cause(differs("E ∝ Δτ² (all pressures)", **basis), {"energy": energy})
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("b from 1.70 ± 0.02 (n = 40; total K, K_0 control, W)", text)
        self.assertIn("to 1.75 ± 0.05 (n = 40; total K, K_0 steady, W+extension)", text)
        self.assertIn("5–15 standard errors below 2", text)  # 0.25 / 0.05 and 0.3 / 0.02
        self.assertIn("Over all events (the small E near the floor included) b spans 1.20", text)
        energy.append(energy_row(None, "before", None, 1.85, 0.02, "above_floor", k="bulk"))
        text = cause(differs("E ∝ Δτ² (all pressures)", **basis), {"energy": energy})
        self.assertTrue(text.startswith("Measured cause"), text)  # |1.85 - 2| <= 0.2
        self.assertIn("1 of the 4 readings give b within the statement's rule", text)
        self.assertIn("1 of them with the paper's background K_0", text)
        self.assertIn("1.85 ± 0.02", text)

    def test_rs_cause_applies_the_statements_rule_per_group(self):
        basis = dict(kind="rs", pressure=4.0)
        medians = [(1e-6, 0.02), (6e-6, 0.03), (4e-5, 0.2)]
        rows = rs_rows(4.0, "all", 0.05, medians) + rs_rows(4.0, "gouge_gouge", 0.06, medians) \
            + rs_rows(4.0, "gouge_hcp", None, medians)  # no twins' floor: not judged
        text = cause(differs("R_s at 4 MPa", **basis), {"rs": rows})
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED), text)
        self.assertIn("gouge–gouge (floor 0.06): median peak excess at A ≥ 6e-6 up to 0.2, 3.3× "
                      "the floor; above its floor at A = 4e-05", text)
        self.assertNotIn("gouge–hcp", text)
        self.assertIn("No group rises to 10× its own floor", text)
        loud = rs_rows(4.0, "gouge_block", 0.01, [(1e-6, 0.005), (6e-6, 0.2), (4e-5, 0.5)])
        text = cause(differs("R_s at 4 MPa", **basis), {"rs": rows + loud})
        self.assertEqual(text, "Measured cause: counted per interaction group, gouge–block "
                               "reproduces it.")

    def test_regime_cause_reads_the_maps_cells(self):
        cells = [{"source": "this study", "pressure_mpa": p, "velocity": 0.004, "class": c,
                  "slips": n, "drive_distance": 0.25, "k_jump": k, "borderline": False}
                 for p, c, n, k in ((4.0, "transitional", 40, 25.0),
                                    (40.0, "stick-slip", 11, 1274.0))]
        cells.append({"source": "paper", "pressure_mpa": 4.0, "velocity": 0.004,
                      "class": "steady sliding"})
        steady = dict(kind="regime", pressure=4.0, paper_class="steady sliding")
        text = cause(differs("regime at 4 MPa", **steady), cells=cells)
        self.assertTrue(text.startswith(paper_causes.NOT_REPRODUCED + ": no cell of the "
                                        "regime map is steady sliding at V = 0.004"), text)
        self.assertIn("is transitional: 40 slips over D = 0.25 L0", text)
        self.assertIn("4 MPa transitional, 40 MPa stick-slip", text)
        self.assertIn("Over its 2 cells", text)  # the paper's point is not a cell
        stick = dict(kind="regime", pressure=40.0, paper_class="stick-slip")
        text = cause(differs("regime at 40 MPa", **stick), cells=cells)
        self.assertTrue(text.startswith("The regime map's layer reproduces"), text)
        text = cause(differs("regime at 40 MPa", **stick))
        self.assertIn("no regime map with a cell at 40 MPa", text)

    def test_regime_cause_says_what_the_choices_do_at_the_cells_that_decide(self):
        cells = [{"source": "this study", "pressure_mpa": p, "velocity": 0.004, "class": c,
                  "slips": 20, "drive_distance": 0.25, "k_jump": 50.0, "borderline": False}
                 for p, c in ((4.0, "transitional"), (10.0, "transitional"),
                              (20.0, "stick-slip"))]

        def row(name, p, cls, boundary):
            return {"choice": name, "pressure_mpa": p, "velocity": 0.004, "class": cls,
                    "map_boundary": "between 10 and 20 MPa", "boundary": boundary,
                    "moved": boundary != "between 10 and 20 MPa"}
        choices = [row("damped", 10.0, "transitional", "between 10 and 20 MPa"),
                   row("damped", 20.0, "stick-slip", "between 10 and 20 MPa"),
                   row("thin", 10.0, "stick-slip", "at or below 10 MPa"),
                   row("thin", 20.0, "stick-slip", "at or below 10 MPa")]
        steady = dict(kind="regime", pressure=4.0, paper_class="steady sliding")
        why = paper_causes.causes([differs("regime at 4 MPa", **steady)],
                                  {"mu": [], "rs": [], "energy": []}, cells, 0.004, choices)
        text = why["regime at 4 MPa"]
        self.assertIn("changed at the map's cells that decide (σn = 10 and 20 MPa, V = 0.004; "
                      "damped and thin), 0 of their 4 cells are steady sliding.", text)
        self.assertIn("stays between 10 and 20 MPa with damped.", text)
        self.assertIn("It moves with thin (stick-slip at or below 10 MPa).", text)
        self.assertNotIn("  ", text)
        self.assertTrue(text.endswith("([the map](../regime-map/README.md))"), text)

    def test_clock_cause_compares_the_medians_with_the_floor(self):
        basis = dict(kind="clock_advance", pressure=40.0, floor=0.074,
                     medians=[[2e-6, 0.08], [6e-6, 0.042]])
        text = cause(differs("clock advance at 40 MPa", **basis))
        self.assertIn("At A = 6e-06 the median advance stays within the twins' floor of 0.074",
                      text)
        self.assertIn("At A = 2e-06, below the paper's 6e-6, the advance already exceeds", text)

    def test_statements_without_a_reading_are_not_traced_and_agreeing_ones_get_nothing(self):
        text = cause(differs("K jumps at 40 MPa", kind=None))
        self.assertTrue(text.startswith("Not traced"), text)
        text = cause(differs("μ level at 40 MPa", **MU40))  # no mu readings in the campaign
        self.assertTrue(text.startswith("Not traced: the campaign has no readings"), text)
        why = paper_causes.causes([{"topic": "regime at 40 MPa", "verdict": "agrees"}],
                                  {"mu": [], "rs": [], "energy": []})
        self.assertEqual(why, {})

    def test_a_regime_map_or_its_choices_without_their_columns_are_refused(self):
        for read, text in ((paper_causes.read_regime_cells, "pressure_mpa,velocity\n4,0.004\n"),
                           (paper_causes.read_regime_choices,
                            "choice,pressure_mpa,velocity\ngouge3,10,0.004\n")):
            with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
                f.write(text)
            try:
                with self.assertRaises(ValueError) as e:
                    read(f.name)
                self.assertIn("class", str(e.exception))
            finally:
                os.unlink(f.name)


class Readings(unittest.TestCase):
    def test_tables_show_nulls_as_dashes_and_every_amplitude_when_none_is_listed(self):
        tables = {"mu": [mu_row(4.0, "substrate", None, None, None)],
                  "rs": rs_rows(4.0, "all", 0.05, [(3e-6, 0.02), (5e-5, 0.2)]),
                  "energy": [energy_row(40.0, "steady", None, None, None, "above_floor")]}
        text = "\n".join(paper_readings.readings_section(tables))
        self.assertIn("| 4 | 0.004 | steady | substrate | — | —–— |", text)
        self.assertIn("| MPa | group | floor | 3e-06 | 5e-05 |", text)
        self.assertIn("| 4 | all | 0.05 | 0.02 | 0.2* |", text)
        self.assertIn("| total | steady | W | 40 | — ± — (40) | — |", text)


def main():
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(Published)
    suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(Pieces))
    suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(Causes))
    suite.addTests(unittest.defaultTestLoader.loadTestsFromTestCase(Readings))
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    failed = len(result.failures) + len(result.errors) + len(result.unexpectedSuccesses)
    print("%d passed, %d failed" % (result.testsRun - failed - len(result.skipped), failed))
    return 0 if failed == 0 and result.testsRun > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
