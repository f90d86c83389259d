#!/usr/bin/env python3
"""Figures and key numbers of a gouge campaign folder (Ferdowsi et al. 2013, Figs. 2-10).

Usage: make_report.py DIR [--out OUTDIR]      (OUTDIR defaults to DIR/report)

Reads DIR/campaign.db and the HDF5 run files it names through the package gouge (python/), and
asks the `campaign` program for the weakening thresholds (python/gouge/binary.py says where it
looks; `campaign report` passes itself); writes OUTDIR/<figure>.png and .svg,
OUTDIR/index.html and OUTDIR/summary.json, each atomically (temporary name, then rename).
A figure whose data is missing is skipped with a note in index.html. Exit codes: 0 success,
1 an unexpected error while drawing some figure (the rest is still written), 2 bad input
(missing folder or database). Definitions: reports/README.md.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from reports import interpreter  # noqa: E402

if __name__ == "__main__":
    interpreter.ensure("make_report.py")

import argparse  # noqa: E402
import html  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
import traceback  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap, LogNorm, Normalize  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402

from reports.campaign_data import Campaign, BadInput, MPA_TO_MODEL, gouge  # noqa: E402
from reports.fit import power_law_fit  # noqa: E402
from reports.regime import summary as regime_summary  # noqa: E402
from reports import regime_map  # noqa: E402

FIXED_NOISE = 1e-4       # friction-drop noise level when no usable A = 0 controls exist
NOISE_FACTOR = 3.0       # noise = NOISE_FACTOR x std(friction_drop of A = 0 controls)
MAX_PLOT_POINTS = 4000   # long series are drawn as a min/max envelope of this many bins

matplotlib.rcParams.update({
    "figure.dpi": 110, "savefig.dpi": 130, "font.size": 10, "axes.grid": True,
    "grid.alpha": 0.3, "legend.fontsize": 8, "svg.hashsalt": "gouge",
})
AMP_CMAP = "viridis"
LEVEL_CMAP = "plasma"

# --- small helpers ---------------------------------------------------------------------------


class Skip(Exception):
    """Data for a figure is missing: skip it and say why."""


def fmt_p(p):
    return "%g MPa" % p


def fmt_a(a):
    return "%.3g" % a


def envelope(t, y, nbins=MAX_PLOT_POINTS):
    """Indices that keep the min and max of y in each of nbins chunks (spikes survive)."""
    n = t.size
    if n <= 2 * nbins:
        return np.arange(n)
    k = int(math.ceil(n / float(nbins)))
    m = (n // k) * k
    yy = y[:m].reshape(-1, k)
    lo = np.where(np.isnan(yy), np.inf, yy).argmin(axis=1)
    hi = np.where(np.isnan(yy), -np.inf, yy).argmax(axis=1)
    base = np.arange(yy.shape[0]) * k
    idx = np.concatenate([base + lo, base + hi, np.arange(m, n)])
    return np.unique(idx)


def plot_series(ax, t, y, **kw):
    idx = envelope(t, y)
    ax.plot(t[idx], y[idx], **kw)


def positive_log(ax, y, axis="y", min_ratio=1.0):
    """Log scale if there is anything positive to show and, with min_ratio > 1, if the positive
    values span at least that ratio (narrow ranges read better on a linear axis)."""
    y = np.asarray(y, dtype=float)
    pos = y[np.isfinite(y) & (y > 0)]
    if pos.size and pos.max() >= min_ratio * pos.min():
        (ax.set_yscale if axis == "y" else ax.set_xscale)("log")
        return True
    return False


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


class Output:
    def __init__(self, outdir):
        self.outdir = outdir
        os.makedirs(outdir, exist_ok=True)

    def _tmp(self, name):
        return os.path.join(self.outdir, ".%s.tmp-%d" % (name, os.getpid()))

    def save_figure(self, fig, stem):
        files = []
        for ext in ("png", "svg"):
            name = "%s.%s" % (stem, ext)
            tmp = self._tmp(name)
            try:
                fig.savefig(tmp, format=ext, bbox_inches="tight")
                os.replace(tmp, os.path.join(self.outdir, name))
            finally:
                if os.path.exists(tmp):
                    os.unlink(tmp)
            files.append(name)
        plt.close(fig)
        return files

    def write_text(self, name, text):
        tmp = self._tmp(name)
        try:
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(tmp, os.path.join(self.outdir, name))
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)


# --- key numbers -----------------------------------------------------------------------------


def noise_levels(events, pressures):
    """{pressure: (noise, source)}; see README 'Definitions'."""
    ctrl = [e for e in events if e["amplitude"] == 0 and finite(e["friction_drop"])]
    pooled = np.array([e["friction_drop"] for e in ctrl], dtype=float)
    out = {}
    for p in pressures:
        mine = np.array([e["friction_drop"] for e in ctrl if e["pressure_mpa"] == p], dtype=float)
        if mine.size >= 2 and np.std(mine, ddof=1) > 0:
            out[p] = (NOISE_FACTOR * float(np.std(mine, ddof=1)),
                      "%g x std of friction drop of the %d A=0 runs (controls, twins) at %s"
                      % (NOISE_FACTOR, mine.size, fmt_p(p)))
        elif pooled.size >= 2 and np.std(pooled, ddof=1) > 0:
            out[p] = (NOISE_FACTOR * float(np.std(pooled, ddof=1)),
                      "%g x std of friction drop of the %d A=0 runs (all pressures)"
                      % (NOISE_FACTOR, pooled.size))
        elif pooled.size:
            out[p] = (FIXED_NOISE, "fixed %g: the %d A=0 runs show no spread "
                      "(fewer than 2, or identical drops)" % (FIXED_NOISE, pooled.size))
        else:
            out[p] = (FIXED_NOISE, "fixed %g: no A=0 runs" % FIXED_NOISE)
    return out


def thresholds(events, pressures, noise):
    """{pressure: dict(amplitude or None, medians {A: median drop})}: the smallest A > 0 whose
    median friction drop over vibration times exceeds the noise level."""
    out = {}
    for p in pressures:
        by_a = {}
        for e in events:
            if e["pressure_mpa"] == p and e["amplitude"] > 0 and finite(e["friction_drop"]):
                by_a.setdefault(e["amplitude"], []).append(e["friction_drop"])
        med = {a: float(np.median(v)) for a, v in sorted(by_a.items())}
        thr = next((a for a, m in med.items() if m > noise[p][0]), None)
        out[p] = {"amplitude": thr, "medians": med, "noise": noise[p][0],
                  "noise_source": noise[p][1]}
    return out


# Ferdowsi et al. (2013): no measurable energy release for A <= this (L0) at each pressure (MPa)
PAPER_NO_RELEASE = {4.0: 5e-7, 40.0: 1e-6}
WEAKENING_MEASURES = ("friction_deficit", "energy_release")


def weakening_thresholds(c, pressures):
    """{pressure: {measure: {"by_time": [...], "median": {...}}, "paper_no_release_up_to"}}: the
    rows of `campaign query DIR thresholds` (the rule is the C++'s, orchestrator/measure/
    thresholds.cpp: per vibration time the noise floor is 3 x the RMS of the twins' values; over
    the times, the median of the floors against the median over the times at each A)."""
    rows = gouge.query(c.folder, "thresholds")
    out = {}
    for p in pressures:
        res = {"paper_no_release_up_to": PAPER_NO_RELEASE.get(p)}
        for m in WEAKENING_MEASURES:
            mine = [r for r in rows if r["pressure_mpa"] == p and r["measure"] == m]
            by_time = [{"vibration_index": r["vibration_index"], "t_prime": r["t_prime"],
                        "twins": r["twins"], "noise_floor": r["noise_floor"],
                        "amplitude": r["threshold_amplitude"]}
                       for r in mine if r["vibration_index"] is not None]
            med = next((r for r in mine if r["vibration_index"] is None), None)
            res[m] = {"by_time": by_time,
                      "median": {"twins": med["twins"] if med else 0,
                                 "noise_floor": med["noise_floor"] if med else None,
                                 "amplitude": med["threshold_amplitude"] if med else None}}
        out[p] = res
    return out


def fit_events(events):
    """Events that enter the E vs dtau fit: A > 0, dtau > 0 and E > 0."""
    return [e for e in events if e["amplitude"] > 0 and finite(e["stress_drop"])
            and finite(e["energy_release"]) and e["stress_drop"] > 0 and e["energy_release"] > 0]


def exponent(events):
    ev = fit_events(events)
    if len(ev) < 2:
        return None
    try:
        return power_law_fit([e["stress_drop"] for e in ev], [e["energy_release"] for e in ev])
    except ValueError:
        return None


# --- figures ---------------------------------------------------------------------------------


def level_label(e_or_level, t_prime):
    lvl = e_or_level
    s = ("τ = %.3g MPa" % (lvl / MPA_TO_MODEL)) if finite(lvl) else "τ = ?"
    return s + (", t′ = %.4g" % t_prime if finite(t_prime) else "")


def fig_reference(c, out, p, mark):
    refs = [r for r in c.references() if r["pressure_mpa"] == p]
    if not refs:
        raise Skip("no reference run at %s" % fmt_p(p))
    ref = next((r for r in refs if c.series(r) is not None), None)
    if ref is None:
        raise Skip("the reference run at %s has no readable output" % fmt_p(p))
    s = c.series(ref)
    vt = c.vibration_times(ref)
    # The shear only: the series also holds the consolidation, whose start (μ far below 0 while
    # the servos close the gap) would squash the μ axis.
    cons = c.series(c.run_by_id.get(ref.get("parent"))) if ref.get("parent") else None
    t_shear = float(cons["time"][-1]) if cons is not None and len(cons["time"]) else -np.inf
    keep = s["time"] >= t_shear
    if not keep.any():
        keep = np.ones(len(s["time"]), bool)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    plot_series(a1, s["time"][keep], s["mu"][keep], color="k", lw=0.7)
    plot_series(a2, s["time"][keep], s["kinetic_energy"][keep], color="k", lw=0.7)
    positive_log(a2, s["kinetic_energy"][keep], min_ratio=20)
    for k, tp in vt.items():
        red = mark is not None and k == mark
        for ax in (a1, a2):
            ax.axvline(tp, ls="--", lw=1.2 if red else 0.8, color="r" if red else "tab:blue",
                       alpha=0.9)
    a1.set_ylabel("friction coefficient μ = τ/σn (–)")
    a2.set_ylabel("kinetic energy K_tot (M0 L0² t0⁻²)")
    a2.set_xlabel("time t (t0)")
    if vt:
        a1.set_title("Reference run, σn = %s: %d vibration times (dashed%s)"
                     % (fmt_p(p), len(vt), "; red: Fig. 5 window" if mark is not None else ""))
    else:
        a1.set_title("Reference run, σn = %s (no vibration times recorded yet)" % fmt_p(p))
    files = out.save_figure(fig, "fig3_4_reference_p%gMPa" % p)
    return files, ("Reference run at σn = %s: friction coefficient μ(t) and gouge kinetic energy "
                   "K_tot(t) from the start of shear; dashed lines mark the %d vibration times t′."
                   % (fmt_p(p), len(vt)))


# The paper's statements on its reference runs (Ferdowsi et al. 2013, Sec. 3, Figs. 3 and 4).
PAPER_REGIME = {
    4.0: {"mu_range": [0.2, 0.3], "regime": "steady sliding",
          "k_jumps": "fluctuations release a fraction of the background energy"},
    40.0: {"mu_range": [0.1, 0.3], "regime": "stick-slip",
           "k_jumps": "2-3 orders of magnitude above the background during slips"},
}


def reference_regime(c, p):
    """reports/regime.py's numbers over the second half of the reference's shear (the first half
    holds the loading from consolidation), beside the paper's statements; None without data."""
    ref = next((r for r in c.references() if r["pressure_mpa"] == p and c.series(r) is not None),
               None)
    if ref is None:
        return None
    s = c.series(ref)
    t, drive = s["time"], s["drive_x"]
    moving = np.nonzero(drive != drive[0])[0]  # the series starts with the consolidation's
    if len(moving) < 4:
        return None
    t_from = 0.5 * (t[moving[0]] + t[-1])
    sel = t >= t_from
    r = regime_summary(t[sel], s["mu"][sel], s["kinetic_energy"][sel],
                       k_bulk=s["kinetic_energy_bulk"][sel])
    r.pop("slips")
    out = {k: _clean(v) for k, v in r.items()}
    out.update({"t_from": float(t_from), "t_to": float(t[-1]),
                "paper": PAPER_REGIME.get(float(p))})
    return out


def pick_window(c, events, p):
    """Vibration index at pressure p for Fig. 5: largest friction drop at the largest amplitude
    run at that pressure (ranked; the first with readable files wins)."""
    ev = [e for e in events if e["pressure_mpa"] == p and e["amplitude"] > 0
          and e["vibration_index"] is not None]
    if not ev:
        return None, []
    amax = max(e["amplitude"] for e in ev)
    ranked = sorted((e for e in ev if e["amplitude"] == amax),
                    key=lambda e: -(e["friction_drop"] if finite(e["friction_drop"]) else -1e300))
    order = [e["vibration_index"] for e in ranked]
    # indices never run at the largest amplitude come last, by their best drop
    rest = sorted({e["vibration_index"] for e in ev} - set(order),
                  key=lambda k: -max(e["friction_drop"] for e in ev if e["vibration_index"] == k))
    return amax, order + rest


def fig_window(c, out, events, p):
    amax, order = pick_window(c, events, p)
    if not order:
        raise Skip("no perturbed runs with measures at %s" % fmt_p(p))
    for k in order:
        ev = [e for e in events if e["pressure_mpa"] == p and e["vibration_index"] == k
              and e["amplitude"] > 0]
        ref = c.run_by_id.get(ev[0]["reference_id"])
        rs = c.series(ref)
        pert = [(e, c.series(c.run_by_id[e["id"]])) for e in ev]
        pert = [(e, s) for e, s in pert if s is not None]
        if rs is not None and pert:
            break
    else:
        raise Skip("no vibration time at %s has readable reference and perturbed files"
                   % fmt_p(p))
    e0 = pert[0][0]
    tp = e0["t_prime"]
    wb = e0.get("window_begin") if finite(e0.get("window_begin")) else tp - 0.04
    we = e0.get("window_end") if finite(e0.get("window_end")) else tp + 0.06
    pad = 0.25 * (we - wb)
    lo, hi = wb - pad, we + 0.1 * pad
    amps = sorted({e["amplitude"] for e, _ in pert})
    norm = LogNorm(vmin=amps[0], vmax=amps[-1]) if amps[0] < amps[-1] else \
        Normalize(vmin=amps[0] * 0.5, vmax=amps[0] * 1.5)
    cmap = plt.get_cmap(AMP_CMAP)
    fig, axes = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    names = [("mu", "friction coefficient\nμ (–)"),
             ("kinetic_energy", "kinetic energy\nK_tot (M0 L0² t0⁻²)"),
             ("slip_stick_ratio", "slipping/sticking\ncontacts R_s (–)")]
    for ax, (key, lab) in zip(axes, names):
        sel = (rs["time"] >= lo) & (rs["time"] <= hi)
        for e, s in sorted(pert, key=lambda es: es[0]["amplitude"]):
            m = (s["time"] >= lo) & (s["time"] <= hi)
            ax.plot(s["time"][m], s[key][m], color=cmap(norm(e["amplitude"])), lw=0.8)
        ax.plot(rs["time"][sel], rs[key][sel], color="k", lw=1.3, label="reference")
        ax.axvline(wb, ls="--", color="0.3", lw=0.8)
        ax.axvline(we, ls="--", color="0.3", lw=0.8)
        ax.set_ylabel(lab)
        if key == "kinetic_energy":
            vals = np.concatenate([rs[key][sel]] + [s[key] for _, s in pert])
            positive_log(ax, vals, min_ratio=20)
    axes[0].legend(loc="lower left")
    fig.align_ylabels(axes)
    axes[-1].set_xlabel("time t (t0)")
    axes[-1].set_xlim(lo, hi)
    lvl = e0["tau_level"]
    axes[0].set_title("σn = %s, vibration %d (%s); dashed: window W"
                      % (fmt_p(p), e0["vibration_index"], level_label(lvl, tp)))
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes, shrink=0.6,
                 label="vibration amplitude A (L0)")
    files = out.save_figure(fig, "fig5_window_p%gMPa" % p)
    return files, ("μ, K_tot and R_s through vibration window W at σn = %s, t′ = %.4g "
                   "(largest drop at the largest amplitude): reference black, %d amplitudes "
                   "coloured by A." % (fmt_p(p), tp, len(amps)))


def lines_by_level(events, p, ykey, positive_only):
    """{vibration_index: (tau_level, t', amplitudes, values)} at pressure p, A > 0."""
    out = {}
    for e in events:
        if e["pressure_mpa"] != p or not e["amplitude"] > 0 or not finite(e[ykey]):
            continue
        if positive_only and not e[ykey] > 0:
            continue
        k = e["vibration_index"]
        d = out.setdefault(k, [e["tau_level"], e["t_prime"], [], []])
        d[2].append(e["amplitude"])
        d[3].append(e[ykey])
    return {k: (v[0], v[1], np.array(v[2]), np.array(v[3]))
            for k, v in sorted(out.items(), key=lambda kv: (kv[0] is None, kv[0] or 0))}


def fig_vs_amplitude(c, out, events, pressures, ykey, ylabel, stem, loglog, thr):
    ev = [e for e in events if e["amplitude"] > 0]
    if not ev:
        raise Skip("no perturbed runs with A > 0 and measures")
    fig, axes = plt.subplots(1, len(pressures), figsize=(5.2 * len(pressures), 4.4),
                             squeeze=False)
    omitted = 0
    for ax, p in zip(axes[0], pressures):
        lines = lines_by_level(events, p, ykey, loglog)
        omitted += sum(1 for e in ev if e["pressure_mpa"] == p and finite(e[ykey])
                       and not e[ykey] > 0) if loglog else 0
        levels = [v[0] for v in lines.values() if finite(v[0])]
        spread = levels and (max(levels) - min(levels)) > 1e-9 * max(abs(x) for x in levels)
        norm = Normalize(vmin=min(levels) / MPA_TO_MODEL, vmax=max(levels) / MPA_TO_MODEL) \
            if spread else None
        cmap = ListedColormap(plt.get_cmap(LEVEL_CMAP)(np.linspace(0.0, 0.85, 256)))
        # lines in order of shear-stress level; few lines: colour by rank (distinct colours,
        # legend), many: colour by value (colorbar)
        order = sorted(lines, key=lambda k: (lines[k][0] if finite(lines[k][0]) else np.inf, k))
        by_rank = len(lines) <= 7
        for i, k in enumerate(order):
            lvl, tp, a, y = lines[k]
            o = np.argsort(a)
            if by_rank:
                col = cmap(i / max(len(order) - 1, 1))
            elif norm is not None and finite(lvl):
                col = cmap(norm(lvl / MPA_TO_MODEL))
            else:
                col = "C%d" % (i % 10)
            ax.plot(a[o], y[o], "o-", ms=3.5, lw=1, color=col, label=level_label(lvl, tp))
        ax.set_xscale("log")
        if loglog:
            positive_log(ax, [v for l in lines.values() for v in l[3]])
        if not loglog and thr is not None:
            ax.axhline(thr[p]["noise"], ls=":", color="0.4", lw=1, label="noise level")
        if thr is not None and thr[p]["amplitude"] is not None:
            ax.axvline(thr[p]["amplitude"], ls="--", color="0.6", lw=0.8,
                       label="threshold A")
        ax.set_xlabel("vibration amplitude A (L0)")
        ax.set_ylabel(ylabel)
        ax.set_title("σn = %s" % fmt_p(p))
        if not lines:
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center")
        elif by_rank:
            ax.legend(loc="best", title="shear-stress level")
        else:
            if norm is not None:
                fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax,
                             label="shear-stress level τ(t′) (MPa)")
            ax.legend(handles=[h for h in ax.get_lines() if h.get_label() in
                               ("noise level", "threshold A")], loc="upper left")
    if omitted:
        fig.text(0.01, 0.005, "%d events with value ≤ 0 not shown on log axes" % omitted,
                 fontsize=8, color="0.3")
    fig.tight_layout()
    return out.save_figure(fig, stem), omitted


def fig_vs_level(c, out, events, pressures):
    ev = [e for e in events if e["amplitude"] > 0 and finite(e["friction_drop"])]
    if not ev:
        raise Skip("no perturbed runs with A > 0 and measures")
    if not any(finite(e["tau_level"]) for e in ev):
        raise Skip("no shear-stress level known (fork_points.shear_stress empty and no "
                   "readable reference series)")
    fig, axes = plt.subplots(1, len(pressures), figsize=(5.2 * len(pressures), 4.4),
                             squeeze=False)
    cmap = plt.get_cmap(AMP_CMAP)
    for ax, p in zip(axes[0], pressures):
        mine = [e for e in ev if e["pressure_mpa"] == p and finite(e["tau_level"])]
        amps = sorted({e["amplitude"] for e in mine})[-3:]
        for i, a in enumerate(amps):
            pts = sorted((e["tau_level"] / MPA_TO_MODEL, e["friction_drop"])
                         for e in mine if e["amplitude"] == a)
            x, y = zip(*pts)
            ax.plot(x, y, "o-", ms=4, lw=1, color=cmap(0.15 + 0.7 * i / max(len(amps) - 1, 1)),
                    label="A = %s L0" % fmt_a(a))
        ax.set_xlabel("shear-stress level τ(t′) (MPa)")
        ax.set_ylabel("friction drop Δμ (–)")
        ax.set_title("σn = %s" % fmt_p(p))
        if amps:
            ax.legend(loc="best")
        else:
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center")
    fig.tight_layout()
    return out.save_figure(fig, "fig7_drop_vs_level")


def fig_energy_vs_stress(c, out, events, pressures, fit):
    ev = fit_events(events)
    if len(ev) < 2 or fit is None:
        raise Skip("fewer than 2 events with A > 0, Δτ > 0 and E > 0")
    fig, ax = plt.subplots(figsize=(6.2, 5))
    markers = "os^Dvp"
    for i, p in enumerate(pressures):
        pts = [(e["stress_drop"] / MPA_TO_MODEL, e["energy_release"]) for e in ev
               if e["pressure_mpa"] == p]
        if pts:
            x, y = zip(*pts)
            ax.plot(x, y, markers[i % len(markers)], ms=5, mfc="none", color="C%d" % i,
                    label="σn = %s (%d events)" % (fmt_p(p), len(pts)))
    xs = np.array([e["stress_drop"] for e in ev])
    xx = np.geomspace(xs.min(), xs.max(), 50)
    ax.plot(xx / MPA_TO_MODEL, 10 ** fit["a"] * xx ** fit["b"], "k-", lw=1.2,
            label="fit log E = a + b log Δτ")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("shear-stress drop Δτ = Δμ σn (MPa)")
    ax.set_ylabel("energy release E (M0 L0² t0⁻²)")
    err = ("± %.2g" % fit["b_err"]) if finite(fit["b_err"]) else "(no error: n < 3)"
    ax.text(0.04, 0.96, "b = %.3f %s (1σ)\nn = %d events" % (fit["b"], err, fit["n"]),
            transform=ax.transAxes, va="top", fontsize=11,
            bbox=dict(boxstyle="round", fc="white", ec="0.6"))
    ax.legend(loc="lower right")
    ax.set_title("Energy release vs shear-stress drop")
    fig.tight_layout()
    return out.save_figure(fig, "fig10_energy_vs_stress_drop")


def fig_clock_advance(out, events):
    """The advance of the next slip after W against the amplitude, per vibration time (coloured
    by its shear-stress level), with the twins' spread as the chaos band (docs/reference/database.md)."""
    clock = [e for e in events if finite(e.get("ref_next_slip"))]
    if not clock:
        raise Skip("the reference does not slip again within the horizon after any vibration "
                   "time")
    pressures = sorted({e["pressure_mpa"] for e in clock})
    fig, axes = plt.subplots(1, len(pressures), figsize=(5.6 * len(pressures), 4.4),
                             squeeze=False)
    for ax, p in zip(axes[0], pressures):
        mine = [e for e in clock if e["pressure_mpa"] == p]
        twins = [e["clock_advance"] for e in mine if e.get("twin") and finite(e["clock_advance"])]
        spread = float(np.sqrt(np.mean(np.square(twins)))) if twins else float("nan")
        if finite(spread):
            ax.axhspan(-3 * spread, 3 * spread, color="0.85", zorder=0,
                       label="3 × twins' RMS advance (%d twins)" % len(twins))
        levels = [e["tau_level"] for e in mine if finite(e["tau_level"])]
        norm = Normalize(min(levels), max(levels)) if levels else Normalize(0, 1)
        cmap = plt.get_cmap("viridis")
        for e in mine:
            if e.get("twin") or not e["amplitude"] > 0 or not finite(e["clock_advance"]):
                continue
            ax.plot(e["amplitude"], e["clock_advance"], "o", ms=5,
                    color=cmap(norm(e["tau_level"])) if finite(e["tau_level"]) else "k")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xscale("log")
        ax.set_xlabel("vibration amplitude A (L0)")
        ax.set_ylabel("advance of the next slip (t0)")
        ax.set_title("σn = %s" % fmt_p(p))
        if levels:
            fig.colorbar(ScalarMappable(norm=Normalize(min(levels) / MPA_TO_MODEL,
                                                       max(levels) / MPA_TO_MODEL), cmap=cmap),
                         ax=ax, label="shear-stress level τ(t′) (MPa)")
        ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    files = out.save_figure(fig, "fig_clock_advance")
    return files, ("Clock advance — the reference's next slip after W minus the perturbed run's "
                   "(> 0: the slip came early), against the amplitude, coloured by the "
                   "shear-stress level at t′; grey: 3 × the twins' RMS advance (the chaos floor).")


def fig_regime_map(c, out):
    """The σn–V map of a study of references only (reports/regime_map.py), its cells in
    regime_map.csv beside it."""
    cells = c.data.records("regimes")
    if not cells:
        raise Skip("no reference has a regime yet (the regimes table is empty)")
    fig, caption = regime_map.draw(cells, plt)
    files = out.save_figure(fig, "regime_map")
    out.write_text("regime_map.csv", regime_map.table_csv(cells))
    return files + ["regime_map.csv"], caption


def r_id(run):
    return run["id"][:12]


# --- the report ------------------------------------------------------------------------------


def build(folder, outdir):
    c = Campaign(folder)
    out = Output(outdir)
    pressures = c.pressures()
    events = c.events()
    noise = noise_levels(events, pressures)
    thr = thresholds(events, pressures, noise)
    weak = weakening_thresholds(c, pressures)
    fit = exponent(events)
    fit_by_p = {p: exponent([e for e in events if e["pressure_mpa"] == p]) for p in pressures}

    figures = []   # dicts: title, files, caption, note
    unexpected = []

    def attempt(title, fn):
        try:
            files, caption = fn()
            figures.append({"title": title, "files": files, "caption": caption, "note": None})
        except Skip as s:
            figures.append({"title": title, "files": [], "caption": None,
                            "note": "skipped: %s" % s})
        except Exception as e:  # a bug, not missing data: report it and carry on
            plt.close("all")
            unexpected.append("%s: %s" % (title, e))
            traceback.print_exc()
            figures.append({"title": title, "files": [], "caption": None,
                            "note": "failed: %s: %s" % (type(e).__name__, e)})

    # PSD
    def psd():
        cands = c.references() + [r for r in c.runs if r["kind"] == "consolidate"] + \
            [r for r in c.runs if r["kind"] == "perturbed"]
        for r in cands:
            if r.get("output") and os.path.isfile(c.output_path(r)) and c.state(r) is not None:
                run = r
                break
        else:
            raise Skip("no run has a readable /state")
        radius, group = c.state(run)
        files = _psd_figure(out, radius, group)
        return files, ("Fig. 2 — particle size distributions (by number) of the roughness layers "
                       "and the gouge, from the final /state of the %s run %s at %s."
                       % (run["kind"], r_id(run), fmt_p(run["pressure_mpa"])))
    attempt("Fig. 2 — particle size distributions", psd)

    # reference runs, with the Fig. 5 window marked
    marks = {p: (pick_window(c, events, p)[1] or [None])[0] for p in pressures}
    if not c.references():
        figures.append({"title": "Figs. 3/4 — reference runs", "files": [], "caption": None,
                        "note": "skipped: no reference runs in the database"})
    for p in pressures:
        attempt("Figs. 3/4 — reference run at %s" % fmt_p(p),
                lambda p=p: _with_caption(fig_reference(c, out, p, marks[p]), "Fig. 3/4 — "))

    for p in pressures:
        attempt("Fig. 5 — one vibration window at %s" % fmt_p(p),
                lambda p=p: _with_caption(fig_window(c, out, events, p), "Fig. 5 — "))

    def f6():
        if not pressures:
            raise Skip("no runs")
        files, _ = fig_vs_amplitude(c, out, events, pressures, "friction_drop",
                                    "friction drop Δμ (–)", "fig6_drop_vs_amplitude", False, thr)
        return files, ("Fig. 6 — friction drop Δμ = max over W of (μ_ref − μ_pert) vs vibration "
                       "amplitude, one line per vibration time (labelled by its shear-stress "
                       "level); dotted: noise level, dashed: threshold amplitude.")
    attempt("Fig. 6 — friction drop vs amplitude", f6)

    def f7():
        if not pressures:
            raise Skip("no runs")
        return fig_vs_level(c, out, events, pressures), (
            "Fig. 7 — friction drop Δμ vs the shear-stress level τ(t′) of the reference at the "
            "vibration time, for the three largest amplitudes at each pressure.")
    attempt("Fig. 7 — friction drop vs shear-stress level", f7)

    def f8():
        if not pressures:
            raise Skip("no runs")
        files, omitted = fig_vs_amplitude(c, out, events, pressures, "energy_release",
                                          "energy release E (M0 L0² t0⁻²)",
                                          "fig8_energy_vs_amplitude", True, thr)
        return files, ("Fig. 8 — energy release E = Σ_W (K_pert − K_ref) γ̇ Δt vs vibration "
                       "amplitude, log-log, one line per vibration time%s."
                       % ("; %d events with E ≤ 0 not shown" % omitted if omitted else ""))
    attempt("Fig. 8 — energy release vs amplitude", f8)

    def f10():
        files = fig_energy_vs_stress(c, out, events, pressures, fit)
        return files, ("Fig. 10 — energy release E vs shear-stress drop Δτ over all events with "
                       "both > 0 (A > 0), log-log, with the least-squares power law "
                       "log E = a + b log Δτ: b = %.3f ± %.2g (n = %d)."
                       % (fit["b"], fit["b_err"], fit["n"]))
    attempt("Fig. 10 — energy release vs shear-stress drop", f10)

    if any('"clock_advance"' in (e.get("params_json") or "") for e in events):
        attempt("Clock advance of the next slip", lambda: fig_clock_advance(out, events))

    if c.data.references_only():
        attempt("Regime map — σn × V", lambda: fig_regime_map(c, out))

    summary = _summary(c, pressures, events, thr, fit, fit_by_p, figures, unexpected)
    summary["weakening_threshold"] = {("%g" % p): w for p, w in weak.items()}
    summary["regime"] = {("%g" % p): reference_regime(c, p) for p in pressures}
    out.write_text("summary.json", json.dumps(summary, indent=1, sort_keys=True, default=_json))
    out.write_text("index.html", _html(c, summary, figures))
    return summary, unexpected


def _with_caption(result, prefix):
    files, caption = result
    return files, prefix + caption


def _psd_figure(out, radius, group):
    layers = [("roughness layers", np.isin(group, (2, 4)), "tab:brown"),
              ("gouge", group == 0, "tab:blue")]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, (name, m, col) in zip(axes, layers):
        r = radius[m]
        if r.size == 0:
            ax.text(0.5, 0.5, "no %s particles" % name, transform=ax.transAxes, ha="center")
        else:
            lo, hi = float(r.min()), float(r.max())
            bins = np.linspace(lo, hi, 21) if hi > lo else np.array([lo - 0.01, hi + 0.01])
            ax.hist(r, bins=bins, weights=np.full(r.size, 100.0 / r.size), color=col,
                    alpha=0.85, edgecolor="white")
            ax.text(0.03, 0.97, "N = %d\nr = %.3g to %.3g L0\nmean %.3g L0"
                    % (r.size, lo, hi, r.mean()), transform=ax.transAxes, va="top",
                    fontsize=9, bbox=dict(boxstyle="round", fc="white", ec="0.7"))
            ax.set_ylim(0, ax.get_ylim()[1] * 1.35)  # room for the box
        ax.set_xlabel("particle radius r (L0)")
        ax.set_ylabel("fraction of particles (%)")
        ax.set_title("PSD of the %s" % name)
    fig.tight_layout()
    return out.save_figure(fig, "fig2_psd")


def _json(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(type(o))


def _clean(v):
    """NaN/inf to None for JSON."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _summary(c, pressures, events, thr, fit, fit_by_p, figures, unexpected):
    counts = {}
    for r in c.runs:
        counts.setdefault(r["kind"], {}).setdefault(r["state"], 0)
        counts[r["kind"]][r["state"]] += 1
    secs = sum(r["seconds"] for r in c.runs if r.get("seconds") is not None)

    def fitd(f):
        return None if f is None else {k: _clean(v) for k, v in f.items()}
    return {
        "folder": c.folder,
        "campaigns": [x["name"] for x in c.campaigns],
        "generated": time.strftime("%Y-%m-%d %H:%M:%S"),
        "pressures_mpa": pressures,
        "events": len([e for e in events if e["amplitude"] > 0]),
        "controls": len([e for e in events if e["amplitude"] == 0 and not e.get("twin")]),
        "twins": len([e for e in events if e.get("twin")]),
        "threshold": {("%g" % p): {"amplitude": thr[p]["amplitude"], "noise": thr[p]["noise"],
                                   "noise_source": thr[p]["noise_source"],
                                   "median_drop_by_amplitude":
                                       {("%g" % a): m for a, m in thr[p]["medians"].items()}}
                      for p in pressures},
        "energy_exponent": fitd(fit),
        "energy_exponent_by_pressure": {("%g" % p): fitd(f) for p, f in fit_by_p.items()},
        "run_counts": counts,
        "runs": len(c.runs),
        "solver_seconds": secs,
        "figures": {f["title"]: (f["files"] if f["files"] else f["note"]) for f in figures},
        "problems": list(c.problems),
        "errors": unexpected,
    }


def _html(c, s, figures):
    e = html.escape
    h = ['<!DOCTYPE html>', '<html><head><meta charset="utf-8">',
         '<title>gouge campaign report: %s</title>' % e(", ".join(s["campaigns"]) or c.folder),
         '<style>body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em}'
         'table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;'
         'padding:2px 8px;text-align:left}img{max-width:100%;border:1px solid #ddd}'
         '.note{color:#a40}.cap{margin:0.2em 0 1.5em 0}</style></head><body>',
         '<h1>gouge campaign report</h1>',
         '<p>Campaign %s, folder <code>%s</code>, generated %s. Definitions: '
         '<code>reports/README.md</code>.</p>'
         % (e(", ".join(s["campaigns"]) or "(none)"), e(c.folder), e(s["generated"])),
         '<h2>Key numbers</h2>', '<table>']

    def row(k, v):
        h.append('<tr><th>%s</th><td>%s</td></tr>' % (e(k), v))
    row("pressures", e(", ".join(fmt_p(p) for p in s["pressures_mpa"]) or "none"))
    row("events (perturbed runs with measures, A > 0)", "%d (+ %d A=0 controls)"
        % (s["events"], s["controls"]))
    for p, t in s["threshold"].items():
        a = t["amplitude"]
        row("threshold amplitude at %s MPa" % p,
            "%s &nbsp;(noise level %.3g: %s)"
            % ("A = %s L0" % fmt_a(a) if a is not None else "none: no amplitude exceeds the noise",
               t["noise"], e(t["noise_source"])))
    for p, g in s.get("regime", {}).items():
        row("reference regime at %s MPa" % p, _regime_cell(g))
    for p, w in s.get("weakening_threshold", {}).items():
        row("weakening threshold at %s MPa (A above 3 × twin spread for good)" % p,
            _weakening_cell(w))
    f = s["energy_exponent"]
    if f is not None:
        err = "%.2g" % f["b_err"] if f["b_err"] is not None else "n/a"
        row("exponent b of E ∝ Δτ^b (all pressures)",
            "b = %.3f ± %s (1σ, n = %d, R² = %s)" % (f["b"], err, f["n"],
                                                       "%.3f" % f["r2"] if f["r2"] is not None
                                                       else "n/a"))
    else:
        row("exponent b of E ∝ Δτ^b", "not fitted: fewer than 2 events with Δτ > 0 and E > 0")
    for p, fp in s["energy_exponent_by_pressure"].items():
        if fp is not None:
            row("exponent b at %s MPa" % p, "%.3f ± %s (n = %d)"
                % (fp["b"], "%.2g" % fp["b_err"] if fp["b_err"] is not None else "n/a", fp["n"]))
    row("total solver time", "%.1f s (%.2f h) over %d runs"
        % (s["solver_seconds"], s["solver_seconds"] / 3600.0, s["runs"]))
    h.append('</table>')
    h.extend(_weakening_table(s.get("weakening_threshold", {})))
    states = ["pending", "running", "done", "failed"]
    h.append('<h3>Runs by kind and state</h3><table><tr><th>kind</th>%s<th>total</th></tr>'
             % "".join("<th>%s</th>" % x for x in states))
    for kind in ("consolidate", "reference", "perturbed"):
        cc = s["run_counts"].get(kind, {})
        h.append("<tr><td>%s</td>%s<td>%d</td></tr>" % (
            kind, "".join("<td>%d</td>" % cc.get(x, 0) for x in states), sum(cc.values())))
    h.append('</table>')
    if s["problems"]:
        h.append('<h3>Run files not read</h3><ul>%s</ul>'
                 % "".join("<li>%s</li>" % e(p) for p in s["problems"]))
    h.append('<h2>Figures</h2>')
    for fg in figures:
        h.append('<h3>%s</h3>' % e(fg["title"]))
        if fg["files"]:
            png = [x for x in fg["files"] if x.endswith(".png")][0]
            svg = [x for x in fg["files"] if x.endswith(".svg")][0]
            h.append('<a href="%s"><img src="%s" alt="%s"></a>' % (e(svg), e(png), e(fg["title"])))
            h.append('<p class="cap">%s (<a href="%s">SVG</a>)</p>' % (e(fg["caption"]), e(svg)))
        else:
            h.append('<p class="note">%s</p>' % e(fg["note"]))
    h.append('</body></html>\n')
    return "\n".join(h)


def _amp(a):
    return "A = %s L0" % fmt_a(a) if a is not None else "none"


def _regime_cell(g):
    if g is None:
        return "no readable reference series"

    def f(v, spec="%.3g"):
        return "n/a" if v is None else spec % v
    ours = ("t = %.4g–%.4g t0: μ mean %s (p5–p95 %s–%s, range %s–%s); %d slips (drop > 0.01 "
            "within 0.05 t0), median drop %s, largest %s, median recurrence %s t0; K background "
            "%s, slip peaks over it: median %s×, largest %s×"
            % (g["t_from"], g["t_to"], f(g["mu_mean"], "%.3f"), f(g["mu_p5"], "%.3f"),
               f(g["mu_p95"], "%.3f"), f(g["mu_min"], "%.3f"), f(g["mu_max"], "%.3f"),
               g["slip_count"], f(g["slip_drop_median"]), f(g["slip_drop_max"]),
               f(g["slip_recurrence_median"]), f(g["k_background"]), f(g["k_jump_median"]),
               f(g["k_jump_max"])))
    if g.get("k_background_bulk") is not None:
        ours += ("; without its 5 largest particle contributions (a spinning rattler shows "
                 "there): background %s, peaks median %s×, largest %s×"
                 % (f(g["k_background_bulk"]), f(g.get("k_jump_median_bulk")),
                    f(g.get("k_jump_max_bulk"))))
    paper = g.get("paper")
    if paper:
        ours += ("<br>paper: %s, μ %.1f–%.1f, K: %s"
                 % (paper["regime"], paper["mu_range"][0], paper["mu_range"][1],
                    html.escape(paper["k_jumps"])))
    return ours


def _weakening_cell(w):
    e = html.escape
    parts = []
    for m, name in (("friction_deficit", "persistent friction deficit"),
                    ("energy_release", "energy release E")):
        med = w[m]["median"]
        if not med["twins"]:
            parts.append("%s: no twins, no noise floor" % name)
            continue
        parts.append("%s: %s (floor %.3g, %d twins per time)"
                     % (name, _amp(med["amplitude"]), med["noise_floor"], med["twins"]))
    paper = w["paper_no_release_up_to"]
    parts.append("paper: no measurable energy release for A ≤ %s L0" % fmt_a(paper)
                 if paper is not None else "paper: not studied at this pressure")
    return "<br>".join(e(x) for x in parts)


def _weakening_table(weak):
    if not weak:
        return []
    h = ['<h3>Weakening thresholds per vibration time</h3>',
         '<p>Noise floor: 3 × the RMS over the twins (amplitude-0 forks nudged by 1e-12 L0) of '
         'each measure against the control; threshold: the smallest A above the floor with every '
         'larger A above it too. Definitions: <code>docs/reference/database.md</code>.</p>',
         '<table><tr><th>σn</th><th>vibration</th><th>t′</th><th>twins</th>'
         '<th>deficit floor</th><th>deficit threshold</th><th>E floor</th>'
         '<th>E threshold</th></tr>']
    for p, w in weak.items():
        for d, en in zip(w["friction_deficit"]["by_time"] + [w["friction_deficit"]["median"]],
                         w["energy_release"]["by_time"] + [w["energy_release"]["median"]]):
            label = d.get("vibration_index", "median")
            tp = "%.4g" % d["t_prime"] if finite(d.get("t_prime")) else ""
            h.append("<tr><td>%s MPa</td><td>%s</td><td>%s</td><td>%d</td><td>%s</td><td>%s</td>"
                     "<td>%s</td><td>%s</td></tr>"
                     % (p, label, tp, d["twins"],
                        "%.3g" % d["noise_floor"] if d["noise_floor"] is not None else "–",
                        _amp(d["amplitude"]),
                        "%.3g" % en["noise_floor"] if en["noise_floor"] is not None else "–",
                        _amp(en["amplitude"])))
    h.append('</table>')
    return h


def main(argv=None):
    ap = argparse.ArgumentParser(description="Draw the figures of a gouge campaign folder.")
    ap.add_argument("dir", help="campaign folder holding campaign.db")
    ap.add_argument("--out", help="output folder (default DIR/report)")
    a = ap.parse_args(argv)
    outdir = a.out or os.path.join(a.dir, "report")
    try:
        summary, unexpected = build(a.dir, outdir)
    except BadInput as e:
        sys.stderr.write("make_report.py: %s\n" % e)
        return 2
    n = sum(1 for v in summary["figures"].values() if isinstance(v, list))
    print("report: %s (%d of %d figures drawn)" % (os.path.join(outdir, "index.html"), n,
                                                   len(summary["figures"])))
    if unexpected:
        sys.stderr.write("make_report.py: %d figure(s) failed: %s\n"
                         % (len(unexpected), "; ".join(unexpected)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
