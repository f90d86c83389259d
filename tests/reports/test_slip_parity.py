#!/usr/bin/env python3
"""The slip rule is written twice, in C++ (orchestrator/measure/slips.cpp, the definition) and in
Python (reports/regime.py `slips`, the same algorithm): this feeds the same synthetic series to
both, the C++ through tests/support/slip_probe, and demands the very same slips, number for
number, at every sample spacing and with uneven sampling.

Run: /usr/bin/python3 tests/reports/test_slip_parity.py [PATH/TO/slip_probe]
     (default build/tests/slip_probe; under a few seconds). Exits non-zero on failure.
"""
import json
import os
import subprocess
import sys
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "reports"))
import regime  # noqa: E402

PROBE = os.path.join(ROOT, "build", "tests", "slip_probe")


def cpp(lines):
    run = subprocess.run([PROBE], input="".join(line + "\n" for line in lines),
                         capture_output=True, text=True, check=True)
    return json.loads(run.stdout)


def cpp_slips(t, mu):
    return [(s["start"], s["end"], s["drop"])
            for s in cpp([f"{a!r} {b!r}" for a, b in zip(map(float, t), map(float, mu))])]


def python_slips(t, mu):
    r = regime.summary(t, mu, np.zeros(len(t)))
    return [(s["t_start"], s["t_end"], s["drop"]) for s in r["slips"]]


def steps(dt, drops, t_end=4.0, loading=0.5, back_after=0.2):
    """A flat mu that falls by each (time, size) of `drops` at once and is back `back_after`
    later: flat peaks and flat bottoms, where the peak is the first sample of the window."""
    t = np.arange(0.0, t_end, dt)
    mu = np.full(len(t), loading)
    for at, size in drops:
        mu[(t >= at) & (t < at + back_after)] -= size
    return t, mu


def ramps(dt, drops, t_end=4.0, loading=0.5, rate=0.01, fall_time=0.0):
    """mu rising by `rate` per t0 that falls by each (time, size) of `drops`, at once or evenly
    over fall_time."""
    t = np.arange(0.0, t_end, dt)
    mu = loading + rate * t
    for at, size in drops:
        mu -= size * (np.clip((t - at) / fall_time, 0.0, 1.0) if fall_time > 0 else t >= at)
    return t, mu


def stick_slip(dt, fall_time=0.0):
    """Loading back to where it was by each drop of 0.03, every 1.3 t0."""
    return ramps(dt, [(1.3 * k, 0.03) for k in range(1, 5)], t_end=6.0, rate=0.03 / 1.3,
                 fall_time=fall_time)


def edge_cases(dt):
    """{name: (t, mu)} of the cases at the edges of the rule, sampled every dt."""
    rng = np.random.default_rng(7)
    out = {}
    # The threshold's edge: a fall of exactly 0.01, and just over and under it.
    out["drop of 0.01, and just over and under it"] = steps(
        dt, [(0.5, 0.01), (1.5, 0.01 + 1e-9), (2.5, 0.01 - 1e-9)])
    out["drops 0.08, 0.1 and 0.15 t0 apart"] = ramps(
        dt, [(0.5, 0.02), (0.58, 0.02), (1.5, 0.02), (1.6, 0.02), (2.5, 0.02), (2.65, 0.02)])
    out["flat-topped drops 0.08 and 0.15 t0 apart"] = steps(
        dt, [(0.5, 0.02), (0.58, 0.03), (1.5, 0.02), (1.65, 0.03)], back_after=0.04)
    t, mu = stick_slip(dt)
    out["clean drops with noise of 0.006"] = (t, mu + rng.uniform(-0.003, 0.003, len(t)))
    t = np.arange(0.0, 3.0, dt)
    out["noise of 0.012 only"] = (t, 0.5 + rng.uniform(-0.006, 0.006, len(t)))
    t = np.arange(0.0, 4.0, dt)
    out["a drop in the last sample"] = (t, np.where(t < t[-1], 0.5, 0.45))
    out["a drop in the last 0.05 t0, falling to the end"] = (
        t, np.where(t < 3.97, 0.5 + 0.01 * t, 0.5397 - (t - 3.97)))
    out["a drop at the first sample"] = (t, np.where(t < dt / 2, 0.5, 0.45 + 0.01 * t))
    out["a fall of 0.02 over 0.04 t0"] = (t, np.where(t < 1.0, 0.5, 0.5 - 0.5 * (t - 1.0)) +
                                          np.where(t > 1.04, 0.5 * (t - 1.04), 0.0))
    return out


def dense_window(slow_fall):
    """Every step (1.5e-5 t0) over [1, 1.2], as a perturbed run samples its window, and 0.0015 t0
    elsewhere: the median spacing is the dense one, and 0.05 t0 is 3333 samples there but 33
    elsewhere. With `slow_fall` mu falls by 0.03 over 0.5 t0 where sampling is sparse (no slip);
    else by 0.02 at once in the dense window and in the sparse part (two slips)."""
    t = np.unique(np.concatenate([np.arange(0.0, 3.0, 0.0015), np.arange(1.0, 1.2, 1.5e-5)]))
    if slow_fall:
        mu = np.where((t >= 2.0) & (t < 2.5), 0.5 - 0.06 * (t - 2.0), 0.5)
        return t, np.where(t >= 2.5, 0.47 + 0.01 * (t - 2.5), mu)
    return t, 0.5 + 0.01 * t - 0.02 * (t >= 1.1) - 0.02 * (t >= 2.2)


def series():
    """{name: (t, mu)}: the cases both must read alike, at spacings that hold 0.05 t0 a whole
    number of times, just over it (0.0015 t0: 33.3 samples) and just under it (0.003 t0: 16.7),
    and sampled unevenly."""
    out = {}
    for dt in (0.0015, 0.0025, 0.003, 0.01, 0.02, 0.025):
        out[f"clean drops, dt {dt}"] = stick_slip(dt)
    out["slow fall: 0.03 over 0.5 t0"] = stick_slip(0.0025, fall_time=0.5)
    out["fall over two samples"] = stick_slip(0.0025, fall_time=0.005)
    for dt in (0.0025, 0.0015, 0.003):
        for name, case in edge_cases(dt).items():
            out[f"{name}, dt {dt}"] = case
    out["a slow fall where a densely sampled series is sparse"] = dense_window(True)
    out["drops in and after a densely sampled window"] = dense_window(False)
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.0005, 0.006, 2000))  # uneven spacing throughout
    out["uneven spacing, clean drops"] = (t, 0.5 + 0.02 * t - 0.03 * np.floor(t / 1.5))
    t, mu = stick_slip(0.003)
    t[1000:] -= 0.2  # time running back once (two series spliced): both walk, neither searches
    out["time running back once"] = (t, mu)
    out["two samples"] = (np.array([0.0, 0.0025]), np.array([0.5, 0.4]))
    out["one sample"] = (np.array([0.0]), np.array([0.5]))
    return out


class SlipParity(unittest.TestCase):
    def test_every_series_gives_the_same_slips_in_both(self):
        for name, (t, mu) in series().items():
            with self.subTest(name):
                self.assertEqual(cpp_slips(t, mu), python_slips(t, mu))

    def test_the_series_show_slips(self):
        counts = {name: len(python_slips(t, mu)) for name, (t, mu) in series().items()}
        self.assertEqual(counts["clean drops, dt 0.0025"], 4)
        self.assertEqual(counts["drop of 0.01, and just over and under it, dt 0.0025"], 2)
        self.assertEqual(counts["drops 0.08, 0.1 and 0.15 t0 apart, dt 0.0025"], 4)
        self.assertEqual(counts["a drop in the last sample, dt 0.0025"], 1)
        self.assertEqual(counts["a slow fall where a densely sampled series is sparse"], 0)
        self.assertEqual(counts["drops in and after a densely sampled window"], 2)
        self.assertEqual(counts["one sample"], 0)

    def test_a_mu_not_a_number_gives_the_same_slip_times_in_both(self):
        # mu = shear / normal stress is NaN where the normal stress is 0 (a first sample): both
        # scans keep their first sample's NaN and pass over later ones.
        t, mu = stick_slip(0.003)
        for where in ([0], [400], [433, 434, 1700]):
            with self.subTest(where=where):
                m = mu.copy()
                m[where] = np.nan
                self.assertEqual([(s, e) for s, e, _ in cpp_slips(t, m)],
                                 regime.slips(t, m))


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        PROBE = sys.argv.pop(1)
    unittest.main(verbosity=1)
