#!/usr/bin/env python3
"""The slip and the weakening-threshold rules are written twice, in C++ (orchestrator/measure/
slips.cpp, thresholds.cpp) and in Python (reports/regime.py `slips`, reports/make_report.py
`weakening_thresholds`): this feeds the same synthetic inputs to both, the C++ through
tests/support/slip_probe, and demands the very same output, number for number.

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
import make_report  # noqa: E402
import regime  # noqa: E402

PROBE = os.path.join(ROOT, "build", "tests", "slip_probe")


def cpp(mode, lines):
    run = subprocess.run([PROBE, mode], input="".join(line + "\n" for line in lines),
                         capture_output=True, text=True, check=True)
    return json.loads(run.stdout)


def cpp_slips(t, mu):
    return [(s["start"], s["end"], s["drop"])
            for s in cpp("slips", [f"{a!r} {b!r}" for a, b in zip(map(float, t), map(float, mu))])]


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


# The edge cases that differ sampled every 0.003 t0: their slip starts at the first sample of
# the window (a flat peak), or their fall ends just at its edge.
DIFFERENT_AT_0_003 = ("drop of 0.01, and just over and under it",
                      "flat-topped drops 0.08 and 0.15 t0 apart", "noise of 0.012 only",
                      "a drop in the last sample", "a fall of 0.02 over 0.04 t0")


def series():
    """{name: (t, mu)}: the cases both definitions must read alike. The sample spacings hold
    0.05 t0 a whole number of times, or just over (0.0015 t0: 33.3 samples), where the two
    definitions' windows are the same samples, and those at 0.003 t0 where it makes no difference
    (KNOWN_DIFFERENT is where it does)."""
    out = {}
    for dt in (0.0015, 0.0025, 0.003, 0.01, 0.02, 0.025):
        out[f"clean drops, dt {dt}"] = stick_slip(dt)
    out["slow fall: 0.03 over 0.5 t0"] = stick_slip(0.0025, fall_time=0.5)
    out["fall over two samples"] = stick_slip(0.0025, fall_time=0.005)
    for dt in (0.0025, 0.0015, 0.003):
        for name, case in edge_cases(dt).items():
            if dt != 0.003 or name not in DIFFERENT_AT_0_003:
                out[f"{name}, dt {dt}"] = case
    out["two samples"] = (np.array([0.0, 0.0025]), np.array([0.5, 0.4]))
    out["one sample"] = (np.array([0.0]), np.array([0.5]))
    return out


def known_different():
    """{name: (t, mu)}: series the two definitions read differently. The C++ windows are 0.05 t0
    of time: the samples within 0.05 t0 (+ 1e-12) of the drop. The Python windows are
    round(0.05 / median spacing) samples: one sample more when 0.05 t0 is just under a whole
    number of samples (0.003 t0, the reference runs' spacing: 17 samples = 0.051 t0 against the
    C++'s 16 = 0.048 t0), and far more or fewer in a series sampled unevenly (dense windows)."""
    out = {f"{name}, dt 0.003": case for name, case in edge_cases(0.003).items()
           if name in DIFFERENT_AT_0_003}
    # Every step (1.5e-5 t0) densely sampled over [1, 1.2], 0.0015 t0 elsewhere: the median
    # spacing is the dense one, so the Python window is 3333 samples, 5 t0 where sampling is
    # sparse, and a fall of 0.03 over 0.5 t0 there is a slip for Python only.
    t = np.unique(np.concatenate([np.arange(0.0, 3.0, 0.0015), np.arange(1.0, 1.2, 1.5e-5)]))
    mu = np.where((t >= 2.0) & (t < 2.5), 0.5 - 0.06 * (t - 2.0), 0.5)
    mu = np.where(t >= 2.5, 0.47 + 0.01 * (t - 2.5), mu)
    out["a slow fall where a densely sampled series is sparse"] = (t, mu)
    return out


KNOWN_DIFFERENT = known_different()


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
        self.assertEqual(counts["one sample"], 0)

    def test_the_known_differences_are_still_there(self):
        # Reported, and neither definition changed here: a series that both come to read alike
        # fails this test, and then belongs in series() above.
        for name, (t, mu) in KNOWN_DIFFERENT.items():
            with self.subTest(name):
                self.assertNotEqual(cpp_slips(t, mu), python_slips(t, mu))


def rows_of(events):
    return [" ".join(repr(float(e[k]) if e[k] is not None else float("nan")) for k in
                     ("pressure_mpa", "vibration_index", "t_prime", "amplitude", "twin",
                      "friction_deficit", "energy_release")) for e in events]


def python_thresholds(events):
    pressures = sorted({e["pressure_mpa"] for e in events})
    out = []
    for p, res in make_report.weakening_thresholds(events, pressures).items():
        for m in make_report.WEAKENING_MEASURES:
            for x in res[m]["by_time"]:
                out.append({"pressure_mpa": p, "vibration_index": x["vibration_index"],
                            "measure": m, "twins": x["twins"], "floor": x["noise_floor"],
                            "amplitude": x["amplitude"]})
            med = res[m]["median"]
            out.append({"pressure_mpa": p, "vibration_index": None, "measure": m,
                        "twins": med["twins"], "floor": med["noise_floor"],
                        "amplitude": med["amplitude"]})
    return sorted(out, key=lambda x: (x["pressure_mpa"], x["measure"],
                                      -1 if x["vibration_index"] is None else x["vibration_index"]))


def cpp_thresholds(events):
    out = cpp("thresholds", rows_of(events))
    return sorted(out, key=lambda x: (x["pressure_mpa"], x["measure"],
                                      -1 if x["vibration_index"] is None else x["vibration_index"]))


def study(rng, pressures=(4.0, 40.0), times=3, amplitudes=(1e-7, 3e-7, 1e-6, 3e-6, 1e-5),
          twins=2, missing=()):
    """Weakening rows of a synthetic study: the measures grow with A over a noise of the twins."""
    events = []
    for p in pressures:
        for i in range(times):
            t_prime = 10.0 + 2.0 * i
            for a in amplitudes:
                events.append({"pressure_mpa": p, "vibration_index": i, "t_prime": t_prime,
                               "amplitude": a, "twin": 0,
                               "friction_deficit": a * 1e3 + rng.normal(0, 1e-4),
                               "energy_release": a * 1e5 + rng.normal(0, 1e-2)})
            for k in range(1, twins + 1):
                events.append({"pressure_mpa": p, "vibration_index": i, "t_prime": t_prime,
                               "amplitude": 0.0, "twin": k,
                               "friction_deficit": rng.normal(0, 1e-3),
                               "energy_release": rng.normal(0, 0.1)})
    for k in missing:
        events[k]["energy_release"] = None  # a measure not measured
    return events


class ThresholdParity(unittest.TestCase):
    def test_studies_give_the_same_thresholds_in_both(self):
        rng = np.random.default_rng(11)
        cases = {"three times, two twins": study(rng),
                 "no twins": study(rng, twins=0),
                 "one time, one twin": study(rng, times=1, twins=1),
                 "four times (an even median)": study(rng, times=4),
                 "measures not measured": study(rng, missing=(1, 4, 9)),
                 "a dip below the floor": study(rng, amplitudes=(1e-7, 1e-5, 1e-8, 2e-5))}
        for name, events in cases.items():
            with self.subTest(name):
                python = python_thresholds(events)
                self.assertTrue(any(x["amplitude"] is not None for x in python) or
                                name == "no twins")
                self.assertEqual(cpp_thresholds(events), python)


if __name__ == "__main__":
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        PROBE = sys.argv.pop(1)
    unittest.main(verbosity=1)
