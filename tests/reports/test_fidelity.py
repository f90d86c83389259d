#!/usr/bin/env python3
"""Tests of reports/fidelity.py (the ladder's error and cost) on synthetic compare rows, and of
scripts/fidelity/ladder.py's refusals of bad input.

Run: /usr/bin/python3 tests/reports/test_fidelity.py   (a few seconds). Exits non-zero on failure.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "reports"))
import fidelity  # noqa: E402

LADDER = os.path.join(ROOT, "scripts", "fidelity", "ladder.py")


def row(measure, z, pressure=40, amplitude=1e-5):
    return {"pressure_mpa": pressure, "amplitude": amplitude, "measure": measure,
            "diff_over_sqrt2_spread": z}


class Error(unittest.TestCase):
    def test_median_of_the_absolute_ratio_and_the_share_beyond_one(self):
        rows = [row("friction_drop", -3.0), row("friction_drop", 0.5), row("energy_release", 0.2),
                row("energy_release", -1.5), row("rs_peak", 0.1)]
        e = fidelity.error(rows)
        self.assertAlmostEqual(e["error"], 0.5)  # |.|: 3, 0.5, 0.2, 1.5, 0.1
        self.assertAlmostEqual(e["beyond_spread"], 0.4)
        self.assertEqual(e["cells"], 5)
        self.assertAlmostEqual(e["by_measure"]["friction_drop"], 1.75)
        self.assertAlmostEqual(e["by_measure"]["rs_peak"], 0.1)

    def test_cells_without_a_spread_are_left_out_and_none_gives_nan(self):
        rows = [row("friction_drop", None), row("friction_drop", float("nan")),
                row("energy_release", 2.0)]
        e = fidelity.error(rows)
        self.assertEqual(e["cells"], 1)
        self.assertAlmostEqual(e["error"], 2.0)
        self.assertTrue(math.isnan(fidelity.error([row("x", None)])["error"]))

    def test_cost_sums_the_runs_and_treats_missing_as_zero(self):
        c = fidelity.cost([{"steps": 1000, "particles": 1e6, "seconds": 10.0},
                           {"steps": None, "particles": 100, "seconds": None},
                           {"steps": 500, "particles": 1e6, "seconds": 2}])
        self.assertEqual(c, {"particle_steps": 1.5e9, "core_seconds": 12.0})


class Output(unittest.TestCase):
    def points(self):
        return [
            {"name": "quick", "kind": "full", "particle_steps": 4e9, "core_seconds": 300,
             "error": 0.0, "beyond_spread": 0.0, "cells": 0},
            {"name": "seed2", "kind": "seed", "particle_steps": 4.1e9, "core_seconds": 310,
             "error": 0.6, "beyond_spread": 0.2, "cells": 90},
            {"name": "seed3", "kind": "seed", "particle_steps": 3.9e9, "core_seconds": 290,
             "error": 0.9, "beyond_spread": 0.3, "cells": 90},
            {"name": "dt_half", "kind": "rung", "particle_steps": 8e9, "core_seconds": 600,
             "error": 0.4, "beyond_spread": 0.1, "cells": 90},
        ]

    def test_the_band_spans_the_seeds_and_needs_two(self):
        self.assertEqual(fidelity.seed_band(self.points()), (0.6, 0.9))
        self.assertIsNone(fidelity.seed_band(self.points()[:2]))

    def test_the_table_has_one_row_per_model_with_its_cost_against_the_full_one(self):
        table = fidelity.markdown(self.points())
        lines = table.strip().splitlines()
        self.assertEqual(len(lines), 2 + 4)
        self.assertIn("| quick | full | 4e+09 | 1.00 |", lines[2])
        self.assertIn("| dt_half | rung | 8e+09 | 2.00 | 600 | 0.40 | 10 % | 90 |", lines[5])

    def test_the_chart_is_written_as_png_and_svg(self):
        d = tempfile.mkdtemp()
        try:
            fidelity.chart(self.points(), os.path.join(d, "fig"))
            for ext in ("png", "svg"):
                self.assertGreater(os.path.getsize(os.path.join(d, "fig." + ext)), 1000)
        finally:
            shutil.rmtree(d)


class LadderRefuses(unittest.TestCase):
    def ladder(self, files):
        d = tempfile.mkdtemp()
        try:
            for name, doc in files.items():
                with open(os.path.join(d, name), "w") as f:
                    f.write(doc if isinstance(doc, str) else json.dumps(doc))
            return subprocess.run([sys.executable, LADDER, "--ladder", d, "--runs",
                                   os.path.join(d, "runs"), "--campaign", sys.executable],
                                  capture_output=True, text=True)
        finally:
            shutil.rmtree(d)

    def assertRefused(self, r, text):
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn(text, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)

    def test_an_empty_folder(self):
        self.assertRefused(self.ladder({}), "no campaign files")

    def test_a_rung_without_a_base_or_with_another_base(self):
        self.assertRefused(self.ladder({"a.json": {"name": "a"}}), "/base: missing")
        self.assertRefused(self.ladder({"a.json": {"base": "x.json"}, "b.json": {"base": "y.json"}}),
                           "every rung must name the same full model")
        self.assertRefused(self.ladder({"a.json": "{not json"}), "a.json")

    def test_a_missing_full_model(self):
        self.assertRefused(self.ladder({"seed2.json": {"base": "nowhere.json"}}),
                           "no such full model")


if __name__ == "__main__":
    unittest.main()
