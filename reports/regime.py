"""The regime of a sheared layer from its mu(t) and K(t): slips by the one rule.

A slip is a drop of mu by more than `drop` (0.01) within `within` (0.05 t0) of time: from a
sample, the samples up to `within` later (with 1e-12 of slack), however many they are. It starts
at the largest mu from `within` before the drop to its bottom (the peak it falls from) and ends
where mu stops falling; slips closer than `merge` (0.1 t0) are one. `slips` is the same algorithm
as orchestrator/measure/slips.cpp, number for number (tests/reports/test_slip_parity.py).
The K background is the median of K outside slips (from `within` before a slip to 0.3 t0 after
it); a slip's jump is its peak K over that background. Given the
bulk K as well (the run file's kinetic_energy_bulk: K without its 5 largest particle
contributions, where a spinning rattler shows), the same three numbers of it carry `_bulk`.
docs/regimes.md uses these numbers; scripts/regimes/analyze.py and bench/validate print them.
"""

import numpy as np

DROP, WITHIN, MERGE, AFTER = 0.01, 0.05, 0.1, 0.3


def _window_ends(t, within):
    """For every sample i, the last sample j with t[j] <= t[i] + within + 1e-12 and the first a
    with t[a] >= t[i] - within - 1e-12, found by walking from i as orchestrator/measure/slips.cpp
    does: a binary search where t never falls (the same samples), the walk itself elsewhere."""
    n = len(t)
    if n < 2 or bool(np.all(t[1:] >= t[:-1])):
        last = np.searchsorted(t, t + within + 1e-12, side="right") - 1
        first = np.searchsorted(t, t - within - 1e-12, side="left")
        return np.maximum(last, np.arange(n)), np.minimum(first, np.arange(n))
    last, first = np.arange(n), np.arange(n)
    for i in range(n):
        while last[i] + 1 < n and t[last[i] + 1] <= t[i] + within + 1e-12:
            last[i] += 1
        while first[i] > 0 and t[first[i] - 1] >= t[i] - within - 1e-12:
            first[i] -= 1
    return last, first


def _first_min(x):
    """The index of the first smallest of x as a scan keeping the first x[k] no later one is below
    (`<`, so a NaN is never taken after the first sample, and one there is kept)."""
    if not np.isnan(x).any():
        return int(np.argmin(x))
    k = 0
    for q in range(1, len(x)):
        if x[q] < x[k]:
            k = q
    return k


def _first_max(x):
    """As _first_min, for the first largest."""
    return _first_min(-x)


def slips(t, mu, drop=DROP, within=WITHIN, merge=MERGE):
    """[(t_start, t_end)] of every slip in the samples (t ascending), exactly as
    orchestrator/measure/slips.cpp finds them: the window of a sample is the samples up to
    `within` (+ 1e-12) of time after it, whatever the spacing."""
    n = min(len(t), len(mu))
    t, mu = np.asarray(t, float)[:n], np.asarray(mu, float)[:n]
    last, first = _window_ends(t, within)
    events, i = [], 0
    while i + 1 < n:
        k = i + _first_min(mu[i:last[i] + 1])
        if not mu[i] - mu[k] > drop:
            i += 1
            continue
        start = first[i] + _first_max(mu[first[i]:k + 1])  # the peak before the fall
        end = k
        while end + 1 < n and mu[end + 1] <= mu[end]:
            end += 1
        if events and t[start] - events[-1][1] < merge:
            events[-1] = (events[-1][0], float(t[end]))
        else:
            events.append((float(t[start]), float(t[end])))
        i = end + 1
    return events


def _median(x):
    return float(np.median(x)) if len(x) else float("nan")


def _jumps(t, k, events):
    """The K background outside the slips and each slip's peak over it."""
    in_slip = np.zeros(len(t), bool)
    peaks = []
    for t0, t1 in events:
        in_slip |= (t >= t0 - WITHIN) & (t <= t1 + AFTER)
        peaks.append(float(k[(t >= t0) & (t <= t1 + WITHIN)].max()))
    background = float(np.median(k[~in_slip] if (~in_slip).any() else k))
    return background, peaks, [p / background for p in peaks] if background > 0 else []


def layer_jump(r):
    """The median K jump of a summary's slips over the layer's background: of the bulk K (where a
    spinning rattler cannot hold the background) when the summary has it, else of K; NaN (or
    None in a cleaned summary) for neither."""
    bulk = r.get("k_jump_median_bulk")
    if bulk is not None and bulk == bulk:
        return bulk
    total = r.get("k_jump_median")
    return float("nan") if total is None else total


def summary(t, mu, k, drop=DROP, k_bulk=None):
    """mu statistics, slips and K jumps of one series, as the report's summary.json keys; with
    `k_bulk` (NaN where the file predates it) also the bulk's background and jumps, over the
    samples that have it."""
    t, mu, k = np.asarray(t, float), np.asarray(mu, float), np.asarray(k, float)
    events = slips(t, mu, drop)
    drops = []
    for t0, t1 in events:
        sel = (t >= t0) & (t <= t1 + WITHIN)
        drops.append(float(mu[sel].max() - mu[sel].min()))
    background, peaks, jumps = _jumps(t, k, events)
    starts = [e[0] for e in events]
    out = {"mu_mean": float(mu.mean()), "mu_p5": float(np.percentile(mu, 5)),
           "mu_p95": float(np.percentile(mu, 95)), "mu_min": float(mu.min()),
           "mu_max": float(mu.max()), "slip_count": len(events),
           "slip_drop_median": _median(drops),
           "slip_drop_max": float(max(drops)) if drops else float("nan"),
           "slip_recurrence_median": _median(np.diff(starts)) if len(starts) > 1
           else float("nan"),
           "k_background": background, "k_jump_median": _median(jumps),
           "k_jump_max": float(max(jumps)) if jumps else float("nan"),
           "slips": [{"t_start": float(a), "t_end": float(b), "drop": d, "k_peak": p}
                     for (a, b), d, p in zip(events, drops, peaks)]}
    if k_bulk is not None:
        kb = np.asarray(k_bulk, float)
        ok = np.isfinite(kb)
        bg, bj = float("nan"), []
        if ok.sum() > 1:
            inside = [(a, b) for a, b in events if t[ok][0] <= a and b <= t[ok][-1]]
            bg, _, bj = _jumps(t[ok], kb[ok], inside)
        out.update({"k_background_bulk": bg, "k_jump_median_bulk": _median(bj),
                    "k_jump_max_bulk": float(max(bj)) if bj else float("nan")})
    return out
