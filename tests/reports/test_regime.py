#!/usr/bin/env python3
"""Tests of reports/regime.py, the one definition of a slip, on synthetic mu(t) and K(t).

Run: /usr/bin/python3 tests/reports/test_regime.py   (under a second). Exits non-zero on failure.
"""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "reports"))
import regime  # noqa: E402

DT = 0.003  # t0 between samples, as a reference run samples


def sawtooth(period, rise, loading=0.4, t_end=10.0, fall_time=0.0):
    """Stick-slip mu: linear loading by `rise` over `period`, then a drop back taking fall_time."""
    t = np.arange(0.0, t_end, DT)
    phase = t % period
    load = period - fall_time
    mu = np.where(phase < load, loading + rise * phase / load,
                  loading + rise * (1.0 - (phase - load) / max(fall_time, DT)))
    return t, mu


class Slips(unittest.TestCase):
    def test_sudden_drops_are_counted_with_their_size_and_recurrence(self):
        t, mu = sawtooth(1.3, 0.03)
        r = regime.summary(t, mu, np.ones_like(t))
        self.assertEqual(r["slip_count"], 7)  # drops at 1.3, 2.6, ..., 9.1
        self.assertAlmostEqual(r["slip_drop_median"], 0.03, delta=0.001)
        self.assertAlmostEqual(r["slip_recurrence_median"], 1.3, delta=2 * DT)

    def test_a_drop_at_the_threshold_or_a_slow_one_is_not_a_slip(self):
        t, mu = sawtooth(1.3, 0.0095)  # below 0.01
        self.assertEqual(regime.summary(t, mu, np.ones_like(t))["slip_count"], 0)
        t, mu = sawtooth(1.3, 0.03, fall_time=0.5)  # 0.03 over 0.5 t0: 0.003 per 0.05 t0
        self.assertEqual(regime.summary(t, mu, np.ones_like(t))["slip_count"], 0)

    def test_drops_closer_than_the_merge_time_are_one_slip(self):
        t = np.arange(0.0, 3.0, DT)
        mu = np.full_like(t, 0.4)
        mu[t >= 1.0] -= 0.02
        mu[t >= 1.06] -= 0.02  # a second drop 0.06 t0 later: the same slip
        r = regime.summary(t, mu, np.ones_like(t))
        self.assertEqual(r["slip_count"], 1)
        self.assertAlmostEqual(r["slip_drop_max"], 0.04, delta=1e-9)

    def test_k_background_and_jump_ratio(self):
        t, mu = sawtooth(1.3, 0.03)
        k = np.full_like(t, 0.01)
        for n in range(1, 8):  # a burst of 1.0 at every slip
            k[np.abs(t - 1.3 * n) < 0.02] = 1.0
        r = regime.summary(t, mu, k)
        self.assertAlmostEqual(r["k_background"], 0.01)
        self.assertAlmostEqual(r["k_jump_median"], 100.0)
        self.assertAlmostEqual(r["k_jump_max"], 100.0)

    def test_a_rattler_hides_the_jumps_of_k_and_not_of_its_bulk(self):
        t, mu = sawtooth(1.3, 0.03)
        bulk = np.full_like(t, 0.01)
        for n in range(1, 8):  # a burst of 1.0 at every slip
            bulk[np.abs(t - 1.3 * n) < 0.02] = 1.0
        k = bulk + 0.5  # one spinning particle holding 0.5 throughout
        r = regime.summary(t, mu, k, k_bulk=bulk)
        self.assertAlmostEqual(r["k_background"], 0.51)
        self.assertLess(r["k_jump_median"], 3.0)
        self.assertAlmostEqual(r["k_background_bulk"], 0.01)
        self.assertAlmostEqual(r["k_jump_median_bulk"], 100.0)
        self.assertAlmostEqual(r["k_jump_max_bulk"], 100.0)
        # A file older than the bulk column: NaN before its restart; only the slips after count.
        older = bulk.copy()
        older[t < 4.0] = np.nan
        r = regime.summary(t, mu, k, k_bulk=older)
        self.assertAlmostEqual(r["k_jump_median_bulk"], 100.0)
        r = regime.summary(t, mu, k, k_bulk=np.full_like(t, np.nan))
        self.assertTrue(np.isnan(r["k_background_bulk"]) and np.isnan(r["k_jump_median_bulk"]))
        self.assertNotIn("k_background_bulk", regime.summary(t, mu, k))

    def test_steady_sliding_has_no_slips_and_nan_slip_statistics(self):
        t = np.arange(0.0, 5.0, DT)
        mu = 0.3 + 0.002 * np.sin(2 * np.pi * t)
        r = regime.summary(t, mu, np.ones_like(t))
        self.assertEqual(r["slip_count"], 0)
        self.assertTrue(np.isnan(r["slip_drop_median"]) and np.isnan(r["k_jump_max"]))
        self.assertAlmostEqual(r["mu_mean"], 0.3, delta=1e-3)


if __name__ == "__main__":
    unittest.main()
