#!/usr/bin/env python3
"""Tests of reports/ (make_report.py and fit.py) on synthetic campaign folders.

Run: python3 tests/reports/test_reports.py     (from anywhere; about 10-20 s)
Builds, in a temporary folder, campaign databases from db/migrations/*.sql with fake runs
and HDF5 run files, runs reports/make_report.py on them and checks the figures, index.html,
summary.json, the fitted E ~ dtau^b exponent and the exit codes. Prints "N passed, M failed" as
its last line and exits non-zero on any failure.
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
from reports import interpreter  # noqa: E402

interpreter.ensure("test_reports.py")

import numpy as np  # noqa: E402
import h5py  # noqa: E402
import json  # noqa: E402
import re  # noqa: E402
import shutil  # noqa: E402
import sqlite3  # noqa: E402
import subprocess  # noqa: E402
import tempfile  # noqa: E402
import unittest  # noqa: E402

from reports.fit import power_law_fit  # noqa: E402
from reports.campaign_data import MPA_TO_MODEL as MPA  # noqa: E402  (the package gouge's)

MIGRATIONS = [os.path.join(ROOT, "db", "migrations", f)
              for f in ("0001_init.sql", "0002_weakening.sql", "0003_clock_advance.sql")]
MAKE_REPORT = os.path.join(ROOT, "reports", "make_report.py")

AMPLITUDES = [1e-7, 1e-6, 1e-5, 4e-5]
VIB_TIMES = {4.0: [1.5, 2.5, 3.5], 40.0: [1.2, 2.5, 3.8]}
EXPECTED_FIGURES = ["fig2_psd", "fig3_4_reference_p4MPa", "fig3_4_reference_p40MPa",
                    "fig5_window_p4MPa", "fig5_window_p40MPa", "fig6_drop_vs_amplitude",
                    "fig7_drop_vs_level", "fig8_energy_vs_amplitude",
                    "fig10_energy_vs_stress_drop", "fig_clock_advance"]


# --- synthetic campaign ----------------------------------------------------------------------

def ref_mu(p, t):
    if p < 10:   # steady sliding: 0.2-0.3 with fluctuations
        return 0.25 + 0.03 * np.sin(2.1 * t) + 0.01 * np.sin(13.0 * t)
    phase = np.mod(t, 1.0)  # stick-slip: slow rise, sudden drop once per t0
    return 0.1 + 0.2 * phase


def ref_ke(p, t):
    k = 1e-3 * (1 + 0.2 * np.sin(7 * t) ** 2)
    if p >= 10:
        k = k + 2.0 * np.exp(-(np.mod(t, 1.0) - 0.0) ** 2 / 1e-4) \
            + 2.0 * np.exp(-(np.mod(t, 1.0) - 1.0) ** 2 / 1e-4)
    return k


def window_shape(t, tp):
    tau, T = 0.01, 0.02
    return 0.5 * (np.tanh((t - tp) / tau) - np.tanh((t - tp - T) / tau))


def write_run_file(path, p, t, mu, ke, rs, radius=None, group=None):
    sig = p * MPA
    n = t.size
    with h5py.File(path, "w") as f:
        g = f.create_group("series")
        cols = {
            "time": t, "step": np.round(t / 1.5e-5), "mu": mu, "shear_stress": mu * sig,
            "normal_stress": np.full(n, sig), "kinetic_energy": ke, "slip_stick_ratio": rs,
            "slipping": rs * 100, "sticking": np.full(n, 100.0), "contacts": np.full(n, 2000.0),
            "thickness": np.full(n, 20.0), "drive_x": 0.004 * t, "drive_y": np.zeros(n),
        }
        for k, v in cols.items():
            g.create_dataset(k, data=np.asarray(v, dtype=float))
        f.create_dataset("scene", data=np.frombuffer(json.dumps({"synthetic": True}).encode(),
                                                     dtype=np.uint8))
        if radius is not None:
            s = f.create_group("state")
            s.create_dataset("radius", data=radius)
            s.create_dataset("group", data=group.astype(np.int32))


def make_campaign(folder, exponent=2.0, files=True, seed=7, log_noise=0.05, runs=True, schema=3):
    """A campaign folder with 2 pressures x 3 vibration times x 4 amplitudes + an A=0 control
    per vibration time (schema 2: + 2 twins of it). Measures follow
    E = c * dtau**exponent * 10**N(0, log_noise); schema 2 adds a persistent friction deficit
    (weakening()). files=False: the database names run files that do not exist (and some runs have
    none). Returns a dict of what was put in (for the assertions)."""
    rng = np.random.default_rng(seed)
    os.makedirs(folder, exist_ok=True)
    con = sqlite3.connect(os.path.join(folder, "campaign.db"))
    for path in MIGRATIONS[:schema]:
        with open(path) as f:
            con.executescript(f.read())
    con.execute("UPDATE schema_version SET version = ?", (schema,))  # as db/store.cpp records it
    con.execute("INSERT INTO campaigns (id, name, file, spec_hash, spec_json, created) "
                "VALUES (1, 'synthetic', 'synthetic.json', 'abc', '{}', 0)")
    info = {"events": [], "controls": [], "twins": []}
    if not runs:
        con.commit()
        con.close()
        return info
    os.makedirs(os.path.join(folder, "runs"), exist_ok=True)

    def add_run(rid, kind, p, out, parent=None, vi=None, tp=None, a=None, state="done",
                seconds=10.0):
        con.execute("INSERT INTO runs (id, campaign_id, kind, pressure_mpa, vibration_index, "
                    "t_prime, amplitude, parent, state, seconds, output, params_json) "
                    "VALUES (?, 1, ?, ?, ?, ?, ?, ?, ?, ?, ?, '{}')",
                    (rid, kind, p, vi, tp, a, parent, state,
                     seconds if state == "done" else None, out))

    c_energy = 1e-4
    for p, tps in VIB_TIMES.items():
        sig = p * MPA
        cons = "cons%g" % p
        add_run(cons, "consolidate", p, None, seconds=50.0)
        ref = "ref%g" % p
        ref_out = "runs/%s.h5" % ref
        add_run(ref, "reference", p, ref_out, parent=cons, seconds=300.0)
        if files:
            t = np.arange(0.0, 4.0, 1e-3)
            radius = np.concatenate([rng.uniform(0.35, 0.55, 400), rng.uniform(0.3, 1.0, 150),
                                     np.ones(200)])
            group = np.concatenate([np.zeros(400), np.where(rng.random(150) < 0.5, 2, 4),
                                    np.where(rng.random(200) < 0.5, 1, 3)])
            write_run_file(os.path.join(folder, ref_out), p, t, ref_mu(p, t), ref_ke(p, t),
                           0.05 + 0.01 * np.sin(3 * t) ** 2, radius, group)
        levels = [float(ref_mu(p, tp) * sig) for tp in tps]
        for vi, tp in enumerate(tps):
            level = levels[vi]
            con.execute("INSERT INTO fork_points VALUES (?, ?, ?, ?, ?, ?, ?)",
                        (ref, vi, tp, tp - 0.1, "runs/ck.h5", level / sig, level))
            twins = [1, 2] if schema >= 2 else []
            for a, twin in [(0.0, None)] + [(0.0, k) for k in twins] + \
                    [(a, None) for a in AMPLITUDES]:
                rid = "pert%g_%d_%g" % (p, vi, a) + ("_twin%d" % twin if twin else "")
                out = "runs/%s.h5" % rid
                if not files and a == AMPLITUDES[0]:
                    out = None
                add_run(rid, "perturbed", p, out, parent=ref, vi=vi, tp=tp, a=a, seconds=20.0)
                if twin:
                    con.execute("UPDATE runs SET twin = ? WHERE id = ?", (twin, rid))
                if a == 0:
                    drop = 1e-4 * (0.5 + vi) + (2e-5 * (-1) ** twin if twin else 0)
                    energy = rng.normal(0, 1e-6) if not twin else 1e-9 * (-1) ** twin * (1 + vi)
                else:
                    drop = 0.01 * (a / 1e-5) ** 0.9 * (level / sig / 0.25)
                    energy = c_energy * (drop * sig) ** exponent * 10 ** rng.normal(0, log_noise)
                deficit = weakening(vi, a, twin)
                (info["controls"] if a == 0 else info["events"]).append((p, vi, a, drop, energy))
                if twin:
                    info["twins"].append((p, vi, a, drop, energy, deficit))
                elif a > 0:
                    info["events"][-1] += (deficit,)
                con.execute("INSERT INTO measures (run_id, window_begin, window_end, mu_start, "
                            "friction_drop, friction_drop_start, stress_drop, energy_release, "
                            "energy_integral, rs_peak, rs_final, rs_ref_peak) "
                            "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                            (rid, tp - 0.04, tp + 0.06, float(ref_mu(p, tp - 0.04)), drop, drop,
                             drop * sig, energy, energy, 0.1, 0.06, 0.05))
                if schema >= 2:
                    con.execute("UPDATE measures SET friction_deficit = ? WHERE run_id = ?",
                                (deficit if twin or a > 0 else 0.0, rid))
                if schema >= 3 and p == 40.0 and (twin or a >= 1e-5):
                    # clock_advance at 40 MPa: the twins within 1e-3 t0, large A a slip earlier
                    advance = 1e-3 * (-1) ** twin if twin else 0.05 * a / 1e-5
                    con.execute("UPDATE runs SET params_json = ? WHERE id = ?",
                                ('{"clock_advance": {"margin": 0.2, "horizon": 1.0}}', rid))
                    con.execute("UPDATE measures SET next_slip = ?, ref_next_slip = ?, "
                                "clock_advance = ? WHERE run_id = ?",
                                (tp + 0.5 - advance, tp + 0.5, advance, rid))
                if files:
                    t = np.arange(tp - 0.1, tp + 0.06 + 1e-9, 1e-4)
                    bump = window_shape(t, tp)
                    mu = ref_mu(p, t) - drop / 0.76 * bump
                    ke = ref_ke(p, t) + 1e3 * a * bump
                    rs = 0.05 + 0.01 * np.sin(3 * t) ** 2 + 2e3 * a * bump
                    write_run_file(os.path.join(folder, out), p, t, mu, ke, rs)
    # runs that have not finished, for the counts
    add_run("pending1", "perturbed", 40.0, None, parent="ref40", vi=0, tp=1.2, a=1e-4,
            state="pending")
    add_run("failed1", "perturbed", 40.0, None, parent="ref40", vi=1, tp=2.5, a=1e-4,
            state="failed")
    con.commit()
    con.close()
    return info


def weakening(vi, a, twin):
    """Persistent friction deficit of the synthetic runs: twins +-1e-5 (1 + vi) (floor
    3e-5 (1 + vi)); a step of 2e-3 from A = 1e-5 up; at vibration 0 a fluke of 1e-3 at A = 1e-7
    that the rule must not take (A = 1e-6 is below the floor)."""
    if twin:
        return 1e-5 * (1 + vi) * (-1) ** twin
    if a >= 1e-5:
        return 2e-3
    return 1e-3 if (vi == 0 and a == 1e-7) else 1e-6


def run_report(folder, *extra):
    return subprocess.run([sys.executable, MAKE_REPORT, folder] + list(extra),
                          capture_output=True, text=True, timeout=120)


def expected_threshold(info, p):
    ctrl = np.array([c[3] for c in info["controls"] if c[0] == p])
    noise = 3 * np.std(ctrl, ddof=1)
    for a in sorted(AMPLITUDES):
        if np.median([e[3] for e in info["events"] if e[0] == p and e[2] == a]) > noise:
            return a, noise
    return None, noise


# --- tests -----------------------------------------------------------------------------------

class FullCampaign(unittest.TestCase):
    """A complete synthetic campaign with run files, exponent 2."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gouge-report-test-")
        cls.dir = os.path.join(cls.tmp, "full")
        cls.info = make_campaign(cls.dir, exponent=2.0)
        cls.proc = run_report(cls.dir)
        cls.out = os.path.join(cls.dir, "report")
        idx = os.path.join(cls.out, "index.html")
        cls.index = open(idx, encoding="utf-8").read() if os.path.exists(idx) else ""
        sj = os.path.join(cls.out, "summary.json")
        cls.summary = json.load(open(sj)) if os.path.exists(sj) else {}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_code_zero(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)

    def test_every_figure_png_and_svg(self):
        for stem in EXPECTED_FIGURES:
            png = os.path.join(self.out, stem + ".png")
            svg = os.path.join(self.out, stem + ".svg")
            self.assertTrue(os.path.isfile(png), png)
            self.assertTrue(os.path.isfile(svg), svg)
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", png)
            self.assertGreater(os.path.getsize(png), 5000, png)
            with open(svg, encoding="utf-8") as f:
                self.assertIn("<svg", f.read(), svg)

    def test_index_references_every_figure(self):
        refs = set(re.findall(r'(?:src|href)="([^"]+)"', self.index))
        for stem in EXPECTED_FIGURES:
            self.assertIn(stem + ".png", refs)
            self.assertIn(stem + ".svg", refs)
        self.assertNotIn("skipped", self.index)
        self.assertNotIn("failed:", self.index)

    def test_no_temporary_files_left(self):
        self.assertEqual([f for f in os.listdir(self.out) if f.startswith(".")], [])

    def test_exponent_recovers_2(self):
        f = self.summary["energy_exponent"]
        self.assertEqual(f["n"], len(self.info["events"]))
        self.assertLess(f["b_err"], 0.1)
        self.assertLessEqual(abs(f["b"] - 2.0), 3 * f["b_err"], f)  # within 3 sigma
        self.assertIn("b = %.3f" % f["b"], self.index)

    def test_threshold_uses_controls(self):
        for p in VIB_TIMES:
            a, noise = expected_threshold(self.info, p)
            self.assertEqual(a, 1e-6)  # the synthetic set puts A = 1e-7 below the noise
            t = self.summary["threshold"]["%g" % p]
            self.assertAlmostEqual(t["noise"], noise, places=12)
            self.assertIn("control", t["noise_source"])
            self.assertEqual(t["amplitude"], a)

    def test_counts_and_seconds(self):
        c = self.summary["run_counts"]
        self.assertEqual(c["reference"], {"done": 2})
        self.assertEqual(c["consolidate"], {"done": 2})
        self.assertEqual(c["perturbed"]["done"], 2 * 3 * 7)  # 4 amplitudes, control, 2 twins
        self.assertEqual(c["perturbed"]["pending"], 1)
        self.assertEqual(c["perturbed"]["failed"], 1)
        self.assertAlmostEqual(self.summary["solver_seconds"], 2 * 50 + 2 * 300 + 42 * 20)
        self.assertEqual((self.summary["controls"], self.summary["twins"]), (6, 12))
        self.assertIn("Runs by kind and state", self.index)


    def test_reference_regime_over_the_second_half_of_the_shear(self):
        slide, stick = self.summary["regime"]["4"], self.summary["regime"]["40"]
        for g in (slide, stick):
            self.assertAlmostEqual(g["t_from"], 2.0, delta=0.01)  # the shear is [0, 4)
        self.assertEqual(slide["slip_count"], 0)
        self.assertTrue(0.2 < slide["mu_min"] < slide["mu_mean"] < slide["mu_max"] < 0.3)
        self.assertEqual(stick["slip_count"], 1)  # the sawtooth's drop at t = 3
        self.assertAlmostEqual(stick["slip_drop_max"], 0.2, delta=0.005)
        self.assertGreater(stick["k_jump_max"], 100)  # a burst of 2 over a background of 1e-3
        self.assertEqual(stick["paper"]["mu_range"], [0.1, 0.3])
        self.assertIn("reference regime at 40 MPa", self.index)

    def test_weakening_threshold_against_twins(self):
        for p, paper in ((4.0, 5e-7), (40.0, 1e-6)):
            w = self.summary["weakening_threshold"]["%g" % p]
            self.assertEqual(w["paper_no_release_up_to"], paper)
            d = w["friction_deficit"]
            # the fluke at A = 1e-7 (vibration 0) is above the floor, A = 1e-6 is not: 1e-5
            self.assertEqual([t["amplitude"] for t in d["by_time"]], [1e-5] * 3)
            for vi, t in enumerate(d["by_time"]):
                self.assertEqual(t["twins"], 2)
                self.assertAlmostEqual(t["noise_floor"], 3e-5 * (1 + vi), places=15)
            self.assertEqual(d["median"]["amplitude"], 1e-5)
            self.assertAlmostEqual(d["median"]["noise_floor"], 6e-5, places=15)
            # E of every event is far above twins of +-1e-9: the smallest amplitude
            self.assertEqual(w["energy_release"]["median"]["amplitude"], 1e-7)
        self.assertIn("weakening threshold at 40 MPa", self.index)
        self.assertIn("paper: no measurable energy release for A ≤ 1e-06 L0", self.index)
        self.assertIn("Weakening thresholds per vibration time", self.index)


class MissingFiles(unittest.TestCase):
    """Database only (run files absent or not recorded), exponent 1.5: no crash, the figures
    that need HDF5 are skipped with a note, the measure figures are drawn."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="gouge-report-test-")
        cls.dir = os.path.join(cls.tmp, "nofiles")
        cls.info = make_campaign(cls.dir, exponent=1.5, files=False, seed=11, schema=1)
        cls.proc = run_report(cls.dir, "--out", os.path.join(cls.tmp, "elsewhere"))
        cls.out = os.path.join(cls.tmp, "elsewhere")
        cls.index = open(os.path.join(cls.out, "index.html"), encoding="utf-8").read()
        cls.summary = json.load(open(os.path.join(cls.out, "summary.json")))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_code_zero(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)

    def test_schema_one_has_no_twins_and_no_weakening_threshold(self):
        w = self.summary["weakening_threshold"]["40"]
        self.assertIsNone(w["friction_deficit"]["median"]["amplitude"])
        self.assertEqual(w["friction_deficit"]["median"]["twins"], 0)
        self.assertIn("no twins, no noise floor", self.index)

    def test_exponent_recovers_1_5(self):
        f = self.summary["energy_exponent"]
        self.assertLessEqual(abs(f["b"] - 1.5), 3 * f["b_err"], f)
        self.assertLess(f["b_err"], 0.1)

    def test_file_figures_skipped_with_note(self):
        for stem in ("fig2_psd", "fig3_4_reference_p4MPa", "fig5_window_p40MPa"):
            self.assertFalse(os.path.exists(os.path.join(self.out, stem + ".png")), stem)
        self.assertGreaterEqual(self.index.count("skipped:"), 5)
        self.assertIn("does not exist", self.index)   # the problems list names the files

    def test_measure_figures_drawn(self):
        for stem in ("fig6_drop_vs_amplitude", "fig7_drop_vs_level", "fig8_energy_vs_amplitude",
                     "fig10_energy_vs_stress_drop"):
            self.assertGreater(os.path.getsize(os.path.join(self.out, stem + ".png")), 5000)
            self.assertIn(stem + ".svg", self.index)


class EmptyAndBadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="gouge-report-test-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_campaign_without_runs(self):
        d = os.path.join(self.tmp, "empty")
        make_campaign(d, runs=False)
        p = run_report(d)
        self.assertEqual(p.returncode, 0, p.stderr)
        index = open(os.path.join(d, "report", "index.html"), encoding="utf-8").read()
        self.assertIn("skipped:", index)
        s = json.load(open(os.path.join(d, "report", "summary.json")))
        self.assertEqual((s["events"], s["runs"], s["energy_exponent"]), (0, 0, None))
        self.assertIn("no reference runs", index)

    def test_nonexistent_folder_exit_2(self):
        d = os.path.join(self.tmp, "does-not-exist")
        p = run_report(d)
        self.assertEqual(p.returncode, 2)
        self.assertIn(d, p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)

    def test_folder_without_db_exit_2(self):
        p = run_report(self.tmp)
        self.assertEqual(p.returncode, 2)
        self.assertIn(os.path.join(self.tmp, "campaign.db"), p.stderr)

    def test_not_a_database_exit_2(self):
        with open(os.path.join(self.tmp, "campaign.db"), "w") as f:
            f.write("not sqlite")
        p = run_report(self.tmp)
        self.assertEqual(p.returncode, 2)
        self.assertIn("campaign.db", p.stderr)


class Fit(unittest.TestCase):
    def test_exact_power_law(self):
        x = np.geomspace(0.1, 100, 20)
        f = power_law_fit(x, 3.0 * x ** 1.5)
        self.assertAlmostEqual(f["b"], 1.5, places=10)
        self.assertAlmostEqual(10 ** f["a"], 3.0, places=8)
        self.assertLess(f["b_err"], 1e-8)

    def test_noisy_recovers_within_error(self):
        rng = np.random.default_rng(3)
        for b in (2.0, 1.5):
            x = 10 ** rng.uniform(-1, 2, 60)
            y = 0.5 * x ** b * 10 ** rng.normal(0, 0.1, x.size)
            f = power_law_fit(x, y)
            self.assertLessEqual(abs(f["b"] - b), 3 * f["b_err"], f)
            self.assertEqual(f["n"], 60)

    def test_error_has_one_sigma_coverage(self):
        # the stated standard error is honest: |b - b_true| <= b_err in ~68% of noisy draws
        rng = np.random.default_rng(5)
        inside, draws = 0, 400
        for _ in range(draws):
            x = 10 ** rng.uniform(-1, 1, 25)
            f = power_law_fit(x, x ** 2.0 * 10 ** rng.normal(0, 0.1, x.size))
            inside += abs(f["b"] - 2.0) <= f["b_err"]
        self.assertGreater(inside / draws, 0.60)
        self.assertLess(inside / draws, 0.76)

    def test_nonpositive_dropped(self):
        f = power_law_fit([1, 2, 4, -1, 0, 8], [1, 4, 16, 5, 5, float("nan")])
        self.assertEqual((f["n"], f["dropped"]), (3, 3))
        self.assertAlmostEqual(f["b"], 2.0)

    def test_too_few_points(self):
        with self.assertRaises(ValueError):
            power_law_fit([1.0, -2.0], [1.0, 2.0])
        f = power_law_fit([1.0, 2.0], [1.0, 4.0])
        self.assertTrue(np.isnan(f["b_err"]))


def main():
    suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
    result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    failed = len(result.failures) + len(result.errors) + len(result.unexpectedSuccesses)
    passed = result.testsRun - failed - len(result.skipped)
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 and result.testsRun > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
