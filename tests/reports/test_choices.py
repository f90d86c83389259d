#!/usr/bin/env python3
"""Tests of scripts/regimes/choices.py (the table of choices of docs/regimes.md) at smoke scale:
two choices, both pressures, real `dem` runs of a few seconds.

Run: python3 tests/reports/test_choices.py [DEM]   (DEM defaults to build/bin/dem)
Prints "N passed, M failed" as its last line and exits non-zero on any failure.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts", "regimes"))
import choices  # noqa: E402
import transmission  # noqa: E402

SCRIPT = os.path.join(ROOT, "scripts", "regimes", "choices.py")
DEM = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin", "dem")


def table(out, *extra):
    return subprocess.run([sys.executable, SCRIPT, "--scale", "smoke", "--out", out, "--dem", DEM,
                           "--jobs", "2", "--only", "baseline", "no_preshear"] + list(extra),
                          capture_output=True, text=True, timeout=600)


class SmokeTable(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gouge-choices-test-")
        cls.out = os.path.join(cls.tmp, "t")
        cls.proc = table(cls.out)
        path = os.path.join(cls.out, "choices.json")
        cls.doc = {}
        if os.path.exists(path):
            with open(path) as f:
                cls.doc = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_every_choice_and_pressure_is_measured_and_scored(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertEqual([c["name"] for c in self.doc["choices"]], ["baseline", "no_preshear"])
        for c in self.doc["choices"]:
            self.assertEqual(sorted(c["pressures"]), ["4", "40"])
            for p in c["pressures"].values():
                self.assertLessEqual(p["mu_p5"], p["mu_mean"])
                self.assertLessEqual(p["mu_mean"], p["mu_p95"])
                self.assertGreater(p["mu_err"], 0)
                self.assertEqual(sorted(p["transmission"]), ["1000", "1500", "500"])
                # the bulk K (run files of format 3): finite, at most the whole
                self.assertLessEqual(p["k_background_bulk"], p["k_background"])
            self.assertIn("mu_40", c["score"])
            self.assertTrue(os.path.isfile(os.path.join(self.out, c["name"] + ".png")))
        self.assertIn("| baseline |", self.proc.stdout)

    def test_the_consolidation_is_shared_and_only_40_mpa_is_pre_sheared(self):
        files = os.listdir(self.out)
        self.assertEqual(len([f for f in files if f.startswith("consolidated_")
                              and f.endswith(".h5")]), 2)
        self.assertIn("baseline_40MPa_preshear.h5", files)
        self.assertNotIn("no_preshear_40MPa_preshear.h5", files)
        self.assertNotIn("baseline_4MPa_preshear.h5", files)

    def test_a_second_run_reuses_every_stage(self):
        stamps = {f: os.path.getmtime(os.path.join(self.out, f))
                  for f in os.listdir(self.out) if f.endswith(".h5")}
        again = table(self.out)
        self.assertEqual(again.returncode, 0, again.stderr)
        for f, t in stamps.items():
            self.assertEqual(os.path.getmtime(os.path.join(self.out, f)), t, f)

    def test_bad_input_is_exit_2_with_one_line(self):
        for extra in (["--only", "nonesuch"], ["--consolidated", "40=/nonexistent.h5"],
                      ["--dem", "/nonexistent/dem"]):
            p = table(os.path.join(self.tmp, "bad"), *extra)
            self.assertEqual(p.returncode, 2, (extra, p.stderr))
            self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)


    def test_a_longer_shear_continues_the_shorter_one_and_writes_beside_it(self):
        import h5py
        import numpy as np
        p = subprocess.run([sys.executable, SCRIPT, "--scale", "smoke", "--out", self.out,
                            "--dem", DEM, "--jobs", "2", "--only", "baseline", "--shear", "0.25"],
                           capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr)
        for f in ("choices_0.25t0.json", "choices_0.25t0.md", "baseline_0.25t0.png"):
            self.assertTrue(os.path.isfile(os.path.join(self.out, f)), f)
        with open(os.path.join(self.out, "choices.json")) as f:  # the default table is kept
            self.assertEqual(len(json.load(f)["choices"]), 2)
        short = os.path.join(self.out, "baseline_40MPa_shear.h5")
        long = os.path.join(self.out, "baseline_40MPa_shear_0.25t0.h5")
        with open(os.path.join(self.out, "baseline_40MPa_shear_0.25t0.log")) as f:
            self.assertIn("--restart " + short, f.readline())  # continued, not sheared anew
        with h5py.File(short, "r") as a, h5py.File(long, "r") as b:
            n = len(a["series/time"])
            for k in ("time", "mu", "kinetic_energy"):  # the shorter run's samples, bit for bit
                np.testing.assert_array_equal(b["series/" + k][:n], a["series/" + k][:])
            self.assertAlmostEqual(float(b["series/time"][-1]) - float(a["series/time"][-1]),
                                   0.1, delta=1e-3)

    # scripts/regimes/transmission.py on the baseline shear's end state
    def test_the_driven_sheet_moves_by_the_prescribed_vibration_and_a_slow_one_gets_through(self):
        state = os.path.join(self.out, "baseline_40MPa_shear.h5")
        self.assertTrue(os.path.isfile(state), state)
        out = os.path.join(self.tmp, "transmission")
        doc = transmission.Measurement(DEM, state, out, [100, 1000], 1e-5).measure()
        slow, paper = doc["rows"]
        for r in doc["rows"]:
            # the outer sheet's mean Y is A f(t) sin(...) exactly; f is tanh(1) at its peak and
            # within 1.5 % of it over the 3 periods fitted
            self.assertAlmostEqual(r["driven"] / (1e-5 * math.tanh(1)), 1.0, delta=0.015)
            for part in transmission.PARTS:
                self.assertGreaterEqual(r[part]["transmission"], 0.0)
        # 100 Hz is far below the block's lattice cut-off: the roughness layer moves with it
        self.assertGreater(slow["substrate_roughness"]["transmission"], 0.8)
        self.assertLess(slow["substrate_roughness"]["transmission"], 1.3)
        self.assertEqual([f for f in os.listdir(out) if f.endswith(".h5")], [])
        with open(os.path.join(out, "transmission.json")) as f:
            self.assertEqual(json.load(f)["rows"][1]["frequency"], 1000)

    def test_a_missing_state_is_exit_2_with_one_line(self):
        p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "regimes",
                                                          "transmission.py"),
                            "/nonexistent.h5", "--out", self.tmp, "--dem", DEM],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)


class Pieces(unittest.TestCase):
    def test_merge_replaces_materials_by_pair_and_merges_objects(self):
        base = {"damping": 0, "run": {"dt": 1, "skin": 0.1},
                "materials": [{"between": ["gouge", "gouge"], "mu_static": 0.4},
                              {"between": ["gouge", "hcp"], "mu_static": 0.7}]}
        out = choices.merge(base, {"run": {"skin": 0.03}, "damping": 0.1,
                                   "materials": [{"between": ["gouge", "gouge"],
                                                  "mu_static": 0.2}]})
        self.assertEqual(out["run"], {"dt": 1, "skin": 0.03})
        self.assertEqual(out["damping"], 0.1)
        self.assertEqual([m["mu_static"] for m in out["materials"]], [0.2, 0.7])
        self.assertEqual(base["materials"][0]["mu_static"], 0.4)  # the base is left alone

    def test_score_against_the_paper(self):
        row = {"mu_mean": 0.2, "mu_p5": 0.15, "mu_p95": 0.28, "slip_count": 12,
               "slip_recurrence_median": 1.2, "k_jump_median": 300.0}
        calm = dict(row, mu_mean=0.25, mu_p5=0.22, mu_p95=0.29, slip_count=3,
                    k_jump_median=10.0)
        s = choices.Table.score({40: row, 4: calm})
        self.assertTrue(all(s[k] for k in ("mu_40", "mu_4", "stick_slip_40",
                                           "k_jumps_100x_40", "k_jumps_smaller_4")))
        self.assertEqual(s["distance"], 0.0)
        high = choices.Table.score({40: dict(row, mu_mean=0.45, mu_p5=0.42, mu_p95=0.47)})
        self.assertFalse(high["mu_40"])
        self.assertAlmostEqual(high["distance"], 0.15)


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=2).result
    failed = len(result.failures) + len(result.errors)
    print("%d passed, %d failed" % (result.testsRun - failed, failed))
    sys.exit(1 if failed else 0)
