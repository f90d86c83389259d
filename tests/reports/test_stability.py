#!/usr/bin/env python3
"""Tests of scripts/stability/sweep.py (where each integrator fails) at smoke scale: real `dem`
runs of a few seconds at the paper's step and at 2, 3 (and not 4) x sqrt(m/k): both integrators
blow up at 2 and 3, and the sweep stops climbing after two failures.

Run: python3 tests/reports/test_stability.py [DEM]   (DEM defaults to build/bin/dem)
Exits non-zero on any failure.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "stability", "sweep.py")
DEM = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin", "dem")


def sweep(out, *extra):
    return subprocess.run([sys.executable, SCRIPT, "--scale", "smoke", "--out", out, "--dem", DEM,
                           "--consolidation", "0.3", "--shear", "0.05"] + list(extra),
                          capture_output=True, text=True, timeout=300)


class SmokeSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gouge-stability-test-")
        cls.out = os.path.join(cls.tmp, "s")
        cls.proc = sweep(cls.out, "--factors", "2", "3", "4")
        path = os.path.join(cls.out, "stability.json")
        cls.doc = json.load(open(path)) if os.path.exists(path) else {}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_runs_and_writes_its_table_numbers_and_chart(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        for f in ("stability.json", "stability.md", "fig_stability.png", "fig_stability.svg"):
            self.assertTrue(os.path.exists(os.path.join(self.out, f)), f)

    def test_the_paper_step_runs_and_twice_the_single_contact_step_blows_up(self):
        crit = self.doc["critical_single_contact"]
        self.assertAlmostEqual(crit, 4.405e-5, delta=1e-8)  # dem's own estimate for the scene
        for integrator in ("symplectic_euler", "velocity_verlet"):
            rows = {round(r["factor"], 2): r for r in self.doc["rows"]
                    if r["integrator"] == integrator}
            self.assertEqual(sorted(rows), [0.34, 2.0, 3.0], integrator)  # 4: after 2 failures
            self.assertFalse(rows[0.34]["failed"])
            self.assertAlmostEqual(rows[0.34]["k_growth"], 1.0)
            self.assertTrue(rows[2.0]["blow_up"] and rows[2.0]["failed"], rows[2.0])
            self.assertIn("blow-up", rows[2.0]["message"])
            lim = self.doc["limits"][integrator]
            self.assertEqual(lim["largest_stable"], 1.5e-5)
            self.assertAlmostEqual(lim["smallest_failed"], 2 * crit, delta=1e-8)

    def test_a_second_call_reuses_every_trial(self):
        t = time.time()
        again = sweep(self.out, "--factors", "2", "3", "4")
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertEqual(json.load(open(os.path.join(self.out, "stability.json")))["rows"],
                         self.doc["rows"])
        self.assertLess(time.time() - t, 30)

    def test_bad_factors_are_refused(self):
        bad = sweep(os.path.join(self.tmp, "bad"), "--factors", "1", "0.5")
        self.assertEqual(bad.returncode, 2)
        self.assertIn("ascending", bad.stderr)


if __name__ == "__main__":
    unittest.main()
