#!/usr/bin/env python3
"""Publish a finished campaign as the paper study: the report's figures and summary.json, the
friction-drop table as CSV, and a page that sets each statement of Ferdowsi et al. (2013) beside
what the campaign measured, with a verdict and the rule that gave it.

    python3 reports/paper_study.py DIR --out docs/paper-study

Exit codes as make_report.py: 0 written, 1 a figure failed (the rest is still written), 2 bad
input (missing folder or database, one line on stderr). Definitions: reports/README.md.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from reports import interpreter  # noqa: E402

if __name__ == "__main__":
    interpreter.ensure("paper_study.py")

import argparse  # noqa: E402
import csv  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402

import numpy as np  # noqa: E402

from reports import make_report  # noqa: E402
from reports.campaign_data import MPA_TO_MODEL, BadInput, Campaign  # noqa: E402
from reports.paper_causes import (causes, exponent_agrees, read_regime_cells,  # noqa: E402
                                  read_regime_choices, rs_agrees)
from reports.paper_readings import readings_section  # noqa: E402
from reports.regime import layer_jump  # noqa: E402
from gouge import binary  # noqa: E402  (campaign_data put the package on the path)

# The readings beside the measures (`campaign query DIR TABLE`), by the names paper_causes uses.
READING_TABLES = {"mu": "mu-readings", "rs": "rs-groups", "energy": "energy-exponents"}
DROP_COLUMNS = ["pressure_mpa", "vibration_index", "t_prime", "tau_level_mpa", "amplitude",
                "twin", "friction_drop", "friction_drop_cycle", "friction_deficit",
                "stress_drop", "energy_release", "energy_release_after", "rs_peak", "rs_ref_peak",
                "rs_excess_peak", "rs_excess_end", "next_slip", "ref_next_slip", "clock_advance",
                "run_id"]


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def _median(values):
    v = [x for x in values if finite(x)]
    return float(np.median(v)) if v else float("nan")


# --- the campaign's cost ------------------------------------------------------------------------

def busy_seconds(runs):
    """Wall seconds during which at least one run was running: the union of the runs'
    [started, finished] intervals (an interrupted campaign's idle gaps do not count; each run's
    last, successful attempt does)."""
    spans = sorted((r["started"], r["finished"]) for r in runs
                   if finite(r.get("started")) and finite(r.get("finished")))
    total, end = 0.0, -math.inf
    for a, b in spans:
        if b <= end:
            continue
        total += b - max(a, end)
        end = b
    return total


def log_seconds(path):
    """Wall seconds of the campaign processes that wrote a campaign log (`campaign run ... >>
    LOG 2>&1`, resumed any number of times): per invocation (from its "[info] campaign NAME in"
    line) the elapsed seconds of its last "[progress]" line, summed; and the invocations. A
    study resumed across sessions has only its last attempts in the database, the log has all."""
    total, invocations, last = 0.0, 0, 0.0
    try:
        lines = open(path, encoding="utf-8", errors="replace").read().splitlines()
    except OSError as e:
        raise BadInput("%s: cannot read the campaign log (%s)" % (path, e.strerror))
    for line in lines:
        if line.startswith("[info] campaign ") and " in " in line:
            total += last
            invocations += 1
            last = 0.0
        elif line.startswith("[progress] ") and line.endswith(" s"):
            try:
                last = float(line.rsplit(",", 1)[1].split()[0])
            except (IndexError, ValueError):
                pass
    return total + last, invocations


def _spec(c):
    for camp in c.campaigns:
        try:
            return json.loads(camp["spec_json"])
        except (ValueError, TypeError):
            pass
    return {}


def _run_steps(c, r, runs):
    """Solver steps a finished run took in all: a reference resumed from a checkpoint records
    only its last attempt's steps, so its span from the end of its consolidation counts."""
    if r["kind"] == "reference":
        dt = _dt(c, r)
        start = _end_time(c, runs.get(r.get("parent")))
        end = _end_time(c, r)
        if finite(dt) and finite(start) and finite(end) and end > start:
            return round((end - start) / dt)
    return r["steps"]


def _catch_up_particle_steps(c, runs):
    """The fork jobs: each runs its reference from the latest checkpoint at or before the fork
    time (checkpoints every `fork_checkpoint_every`, else `checkpoint_every`, from the start of
    shear) to the fork time."""
    shear = _spec(c).get("shear", {})
    spacing = shear.get("fork_checkpoint_every") or shear.get("checkpoint_every") or 0
    total = 0.0
    for fp in c.fork_points:
        ref = runs.get(fp.get("reference_id"))
        if ref is None or not spacing or not finite(ref.get("particles")):
            continue
        dt = _dt(c, ref)
        t_shear = _end_time(c, runs.get(ref.get("parent")))
        if finite(dt) and finite(t_shear) and finite(fp.get("fork_time")):
            total += math.fmod(fp["fork_time"] - t_shear, spacing) / dt * ref["particles"]
    return total


def cost(c):
    """Particle-steps run (every finished run in all its attempts' steps, and the fork jobs'
    catch-up), and what re-running every perturbed run from the start of its reference's shear
    would have cost instead (the saving of forking from checkpoints)."""
    runs = {r["id"]: r for r in c.runs}
    done = [r for r in c.runs if r["state"] == "done" and finite(r.get("steps"))
            and finite(r.get("particles"))]
    run = sum(_run_steps(c, r, runs) * r["particles"] for r in done) + \
        _catch_up_particle_steps(c, runs)
    perturbed = [r for r in done if r["kind"] == "perturbed"]
    forked = sum(r["steps"] * r["particles"] for r in perturbed)
    from_start = 0.0
    for r in perturbed:
        ref = runs.get(r.get("parent"))
        dt = _dt(c, ref)
        if ref is None or not finite(dt) or not finite(r.get("t_prime")):
            continue
        cons = runs.get(ref.get("parent"))
        t_shear = _end_time(c, cons)
        if not finite(t_shear):
            continue
        # The forked run ends where it ends; from the start it would also run t_shear -> fork.
        fork_start = r["t_prime"] - _fork_lead(c)
        from_start += r["particles"] * (r["steps"] + max(0.0, fork_start - t_shear) / dt)
    return {"particle_steps": run, "perturbed_particle_steps": forked,
            "perturbed_from_start_particle_steps": from_start,
            "saving_factor": from_start / forked if forked > 0 and from_start > 0
            else float("nan")}


def _dt(c, run):
    """The time step of a run, from its series (time and step of the first and last sample)."""
    s = c.series(run) if run else None
    if not s or len(s["time"]) < 2 or not np.all(np.isfinite(s["step"][[0, -1]])):
        return float("nan")
    steps = s["step"][-1] - s["step"][0]
    return float((s["time"][-1] - s["time"][0]) / steps) if steps > 0 else float("nan")


def _fork_lead(c):
    for camp in c.campaigns:
        try:
            return float(json.loads(camp["spec_json"]).get("vibration", {}).get("fork_lead", 0.1))
        except (ValueError, TypeError, AttributeError):
            pass
    return 0.1


def _end_time(c, run):
    """Time at the end of a run (its series' last sample), NaN if unreadable."""
    if run is None:
        return float("nan")
    s = c.series(run)
    if not s or "time" not in s or len(s["time"]) == 0:
        return float("nan")
    return float(s["time"][-1])


# --- the statements -----------------------------------------------------------------------------

def twin_floor(events, p, key):
    """3 x the RMS of the twins' values of `key` at pressure p (the chaos floor), NaN without."""
    v = [e[key] for e in events if e["pressure_mpa"] == p and e.get("twin") and finite(e.get(key))]
    return 3.0 * float(np.sqrt(np.mean(np.square(v)))) if v else float("nan")


def by_amplitude(events, p, key):
    """{A: median over the vibration times of `key`} for A > 0, twins left out."""
    out = {}
    for e in events:
        if e["pressure_mpa"] != p or e.get("twin") or not e["amplitude"] > 0:
            continue
        out.setdefault(e["amplitude"], []).append(e.get(key))
    return {a: _median(v) for a, v in sorted(out.items())}


def rank_correlation(x, y):
    """Spearman's rank correlation (no ties expected), NaN with fewer than 3 points."""
    pts = [(a, b) for a, b in zip(x, y) if finite(a) and finite(b)]
    if len(pts) < 3:
        return float("nan")
    rx = np.argsort(np.argsort([a for a, _ in pts]))
    ry = np.argsort(np.argsort([b for _, b in pts]))
    return float(np.corrcoef(rx, ry)[0, 1])


def level_slope(events, p, key, amplitudes):
    """Least-squares slope of `key` against the reference's mu at t' (tau level / sigma_n), over
    the given amplitudes' runs: how much more the drop is where the layer is more loaded,
    comparable across pressures."""
    pts = [(e["tau_level"] / (p * MPA_TO_MODEL), e[key]) for e in events
           if e["pressure_mpa"] == p and not e.get("twin") and e["amplitude"] in amplitudes
           and finite(e.get("tau_level")) and finite(e.get(key))]
    if len(pts) < 3 or len({x for x, _ in pts}) < 2:
        return float("nan")
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def verdict(ok):
    return "—" if ok is None else ("agrees" if ok else "differs")


def statements(summary, events):
    """One dict per statement of the paper: what it says, what we measured, the verdict and its
    rule. `None` verdict: not measurable from this campaign."""
    out = []
    regime = summary.get("regime", {})
    weak = summary.get("weakening_threshold", {})

    def add(topic, paper, ours, ok, rule, basis=None):
        """basis: what the statement is about, for its cause (reports/paper_causes.py)."""
        out.append({"topic": topic, "paper": paper, "ours": ours, "verdict": verdict(ok),
                    "rule": rule, "basis": basis or {}})

    for p, lo, hi in [("40", 0.1, 0.3), ("4", 0.2, 0.3)]:
        g = regime.get(p)
        if not g:
            continue
        ours = "mean %.3f, p5–p95 %.3f–%.3f" % (g["mu_mean"], g["mu_p5"], g["mu_p95"])
        add("μ level at %s MPa" % p, "μ within %.1f–%.1f" % (lo, hi), ours,
            lo <= g["mu_p5"] and g["mu_p95"] <= hi,
            "the reference's p5–p95 over the second half of the shear lies inside the range",
            {"kind": "mu_level", "pressure": float(p), "range": [lo, hi]})
    g40, g4 = regime.get("40"), regime.get("4")
    if g40:
        add("regime at 40 MPa", "stick-slip: slips recur",
            "%d slips, median drop %.3f, largest %.3f, median recurrence %.3g t0"
            % (g40["slip_count"], g40["slip_drop_median"] or float("nan"),
               g40["slip_drop_max"] or float("nan"), g40["slip_recurrence_median"] or float("nan")),
            g40["slip_count"] >= 3, "at least 3 slips (μ drops > 0.01 within 0.05 t0) in the "
            "second half", {"kind": "regime", "pressure": 40.0, "paper_class": "stick-slip"})
        ours = "median %.3g×, largest %.3g× the background %.3g" % (
            g40["k_jump_median"] or float("nan"), g40["k_jump_max"] or float("nan"),
            g40["k_background"] or float("nan"))
        if finite(g40.get("k_jump_median_bulk")):
            ours += ("; without its 5 largest particle contributions: median %.3g×, largest "
                     "%.3g× the background %.3g" % (g40["k_jump_median_bulk"],
                                                     g40["k_jump_max_bulk"] or float("nan"),
                                                     g40["k_background_bulk"]))
        jump40 = layer_jump(g40)
        add("K jumps at 40 MPa", "2–3 orders of magnitude above the background", ours,
            finite(jump40) and jump40 >= 100,
            "the slips' median peak K is ≥ 100× the background (of the bulk K, without its 5 "
            "largest particle contributions, where the run files have it)")
    if g4:
        add("regime at 4 MPa", "steady sliding: small fluctuations",
            "%d slips, median drop %s" % (g4["slip_count"], "%.3f" % g4["slip_drop_median"]
                                           if finite(g4["slip_drop_median"]) else "—"),
            None if not g40 else (g4["slip_drop_median"] or 0) < (g40["slip_drop_median"] or 1),
            "slips at 4 MPa smaller than at 40 MPa (median drop)",
            {"kind": "regime", "pressure": 4.0, "paper_class": "steady sliding"})
    if g40 and g4:
        add("K jumps at 4 MPa against 40 MPa", "clearly smaller than at 40 MPa",
            "median %.3g× against %.3g×" % (layer_jump(g4), layer_jump(g40)),
            (layer_jump(g4) or 0) < (layer_jump(g40) or 0),
            "the median jump ratio at 4 MPa is below the one at 40 MPa (of the bulk K where "
            "both have it)")

    for p, bound in [("40", 1e-6), ("4", 5e-7)]:
        w = weak.get(p, {}).get("energy_release", {}).get("median")
        if not w:
            continue
        a = w.get("amplitude")
        ours = "E above the twins' floor (%.2g) from A = %s L0" % (
            w.get("noise_floor", float("nan")), "%g" % a if a else "none")
        add("threshold at %s MPa" % p, "no measurable energy release for A ≤ %g L0" % bound,
            ours, a is None or a > bound,
            "the smallest A whose median E over the times exceeds 3 × the twins' RMS, with every "
            "larger A above it too, lies above the paper's bound",
            {"kind": "energy_threshold", "pressure": float(p), "bound": bound})
        d = weak.get(p, {}).get("friction_deficit", {}).get("median")
        if d:
            add("weakening threshold at %s MPa (persistent deficit)" % p,
                "(the paper's threshold, read as lasting weakening)",
                "deficit above the twins' floor (%.2g) from A = %s L0" % (
                    d.get("noise_floor", float("nan")),
                    "%g" % d["amplitude"] if d.get("amplitude") else "none"),
                d.get("amplitude") is None or d["amplitude"] > bound,
                "the same rule on the mean μ deficit over the extension after W")

    for p in sorted({e["pressure_mpa"] for e in events}):
        floor = twin_floor(events, p, "rs_excess_peak")
        med = by_amplitude(events, p, "rs_excess_peak")
        if not med or not finite(floor):
            continue
        cells = ", ".join("%g: %.2g" % (a, m) for a, m in med.items())
        add("R_s at %g MPa" % p, "no change for A ≤ 1e-6 L0, a profound one for A ≥ 6e-6",
            "median peak excess of R_s over the control by A: %s; twins' floor %.2g"
            % (cells, floor), rs_agrees(med, floor),
            "A ≤ 1e-6: median excess ≤ the floor (3 × twins' RMS); A ≥ 6e-6: > 10 × the floor",
            {"kind": "rs", "pressure": float(p)})

    slopes = {}
    for p in sorted({e["pressure_mpa"] for e in events}):
        med = by_amplitude(events, p, "friction_drop")
        if len(med) >= 3:
            rho = rank_correlation(list(med), list(med.values()))
            add("friction drop grows with A at %g MPa" % p, "Δμ increases with the amplitude",
                "Spearman ρ = %.2f over %d amplitudes (median Δμ %.2g at %g to %.2g at %g)"
                % (rho, len(med), list(med.values())[0], list(med)[0], list(med.values())[-1],
                   list(med)[-1]),
                finite(rho) and rho >= 0.8,
                "rank correlation of the median raw friction drop with A ≥ 0.8")
        amps = sorted({e["amplitude"] for e in events if e["pressure_mpa"] == p
                       and e["amplitude"] > 0 and not e.get("twin")})[-3:]
        s = level_slope(events, p, "friction_drop", amps)
        slopes[p] = s
        if finite(s):
            add("friction drop grows with the shear-stress level at %g MPa" % p,
                "Δμ larger where the layer is more loaded",
                "slope dΔμ/dμ(t′) = %.3g over the 3 largest amplitudes" % s, s > 0,
                "least-squares slope of the raw friction drop against the reference's μ at t′ > 0")
    if finite(slopes.get(4.0)) and finite(slopes.get(40.0)):
        add("level dependence stronger at 4 MPa", "stronger at 4 MPa than at 40 MPa",
            "slope %.3g at 4 MPa against %.3g at 40 MPa" % (slopes[4.0], slopes[40.0]),
            slopes[4.0] > slopes[40.0], "the 4 MPa slope above the 40 MPa one")

    fits = [("all pressures", summary.get("energy_exponent"))] + \
        [("%s MPa" % p, f) for p, f in sorted(summary.get("energy_exponent_by_pressure",
                                                           {}).items())]
    for name, f in fits:
        if not f or not finite(f.get("b")):
            continue
        ok = exponent_agrees(f["b"], f["b_err"])
        add("E ∝ Δτ² (%s)" % name, "exponent ≈ 2 irrespective of pressure",
            "b = %.2f ± %.2f (n = %d)" % (f["b"], f["b_err"], f["n"]), ok,
            "|b − 2| ≤ max(3 standard errors, 0.2)",
            {"kind": "exponent", "pressure": None if name == "all pressures"
             else float(name.split()[0])})

    clock = [e for e in events if finite(e.get("clock_advance"))]
    if clock:
        for p in sorted({e["pressure_mpa"] for e in clock}):
            floor = twin_floor(clock, p, "clock_advance")
            med = by_amplitude(clock, p, "clock_advance")
            if not med:
                continue
            large = [m for a, m in med.items() if a >= 6e-6]
            small = [m for a, m in med.items() if a < 6e-6]
            ok = None
            if large and finite(floor):
                ok = all(m > floor for m in large) and all(abs(m) <= floor for m in small)
            add("clock advance at %g MPa" % p, "the next large slip comes early for A ≥ 6e-6 L0",
                "median advance by A: %s t0; twins' floor %.2g t0" % (
                    ", ".join("%g: %.3g" % (a, m) for a, m in med.items()), floor), ok,
                "A ≥ 6e-6: median advance > 3 × the twins' RMS; A < 6e-6: within it",
                {"kind": "clock_advance", "pressure": float(p), "floor": floor,
                 "medians": [[a, m] for a, m in med.items()]})
    return out


# --- output ---------------------------------------------------------------------------------------

def drop_table_csv(events):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(DROP_COLUMNS)
    for e in events:
        row = dict(e)
        row["tau_level_mpa"] = e["tau_level"] / MPA_TO_MODEL if finite(e.get("tau_level")) \
            else None
        row["run_id"] = e["id"]
        w.writerow(["" if row.get(k) is None or (isinstance(row.get(k), float) and
                                                 math.isnan(row[k]))
                    else ("%.10g" % row[k] if isinstance(row[k], float) else row[k])
                    for k in DROP_COLUMNS])
    return buf.getvalue()


def read_readings(folder):
    """The three reading tables of the campaign (lists of dicts), and a note of what failed: a
    database from before the readings gives empty tables, not an error."""
    out, failed = {}, []
    for key, table in READING_TABLES.items():
        try:
            out[key] = binary.query(folder, table)
        except BadInput as e:
            out[key] = []
            failed.append(str(e))
    return out, failed


def causes_section(items, why):
    lines = ["## Why the differing statements differ", ""]
    for s in items:
        if s["topic"] in why:
            lines.append("- **%s.** %s" % (s["topic"], why[s["topic"]]))
    return lines + [""]


def page(summary, study, items, note="", why=None, readings=None):
    h = study["hours"]
    lines = [
        "# The paper study: %s" % ", ".join(summary.get("campaigns", [])), "",
        "Ferdowsi et al. (2013), *Effect of boundary vibration on the frictional behavior of a "
        "dense sheared granular layer*, run end to end by `campaign run` and published by "
        "`python3 reports/paper_study.py DIR --out docs/paper-study`. Figures: [report]"
        "(index.html); numbers: [summary.json](summary.json); every perturbed run's measures: "
        "[drops.csv](drops.csv).", "",
        "## Cost", "",
        "| | |", "| --- | --- |",
        "| runs | %d (%s) |" % (summary["runs"], ", ".join(
            "%s %d" % (k, sum(v.values())) for k, v in sorted(summary["run_counts"].items()))),
        ("| wall time of the campaign processes (the campaign log, %d invocations) | %.2f h |"
         % (study["log_invocations"], study["log_hours"]) if finite(study.get("log_hours"))
         else "| wall time of the campaign processes | — (no `--log`) |"),
        "| wall time with a run in progress (last attempts only) | %.2f h |" % h,
        "| solver seconds (sum over runs) | %.0f |" % summary["solver_seconds"],
        "| particle-steps | %.3g |" % study["particle_steps"],
        "| perturbed runs, forked from checkpoints | %.3g particle-steps |"
        % study["perturbed_particle_steps"],
        "| the same runs, each from the start of its reference's shear | %.3g particle-steps "
        "(%.0f× more) |" % (study["perturbed_from_start_particle_steps"],
                             study["saving_factor"]) if finite(study["saving_factor"]) else
        "| the same runs from the start | — |",
        "", "## The paper's statements beside ours", "",
        "| statement | paper | ours | verdict | rule |", "| --- | --- | --- | --- | --- |"]
    for s in items:
        lines.append("| %s | %s | %s | %s | %s |" % (s["topic"], s["paper"], s["ours"],
                                                     s["verdict"], s["rule"]))
    agree = sum(s["verdict"] == "agrees" for s in items)
    differ = sum(s["verdict"] == "differs" for s in items)
    lines += ["", "%d statements agree, %d differ, %d cannot be judged from this campaign."
              % (agree, differ, len(items) - agree - differ), "",
              "![Fig. 6](fig6_drop_vs_amplitude.png)", ""]
    if why:
        lines += causes_section(items, why)
    if readings and any(readings.values()):
        lines += readings_section(readings) + [""]
    if note.strip():
        lines += ["## How this run was made", "", note.strip(), ""]
    return "\n".join(lines)


def publish(folder, outdir, log=None, note_file=None, regime_map=None):
    logged = log_seconds(log) if log else None  # a bad path fails before any output
    try:
        cells = read_regime_cells(regime_map) if regime_map else None
    except (OSError, ValueError) as e:
        raise BadInput("%s: not a regime_map.csv of `campaign report` (%s)" % (regime_map, e))
    beside = os.path.join(os.path.dirname(regime_map), "choices.csv") if regime_map else ""
    try:
        choices = read_regime_choices(beside) if os.path.isfile(beside) else None
    except (OSError, ValueError) as e:
        raise BadInput("%s: not a choices.csv of reports/regime_map_docs.py (%s)" % (beside, e))
    note = ""
    if note_file:
        try:
            with open(note_file, encoding="utf-8") as f:
                note = f.read()
        except OSError as e:
            raise BadInput("%s: cannot read the note (%s)" % (note_file, e.strerror))
    summary, unexpected = make_report.build(folder, outdir)
    c = Campaign(folder)
    events = c.events()
    study = cost(c)
    study["hours"] = busy_seconds(c.runs) / 3600.0
    study["log_hours"] = logged[0] / 3600.0 if logged else float("nan")
    study["log_invocations"] = logged[1] if logged else 0
    items = statements(summary, events)
    readings, failed = read_readings(folder)
    for f in failed:
        sys.stderr.write("paper_study.py: no readings: %s\n" % f)
    shear = _spec(c).get("shear", {})
    velocity = (shear.get("velocities") or [shear.get("velocity", 0.004)])[0]
    why = causes(items, readings, cells, velocity, choices)
    for s in items:
        s["cause"] = why.get(s["topic"])
    summary["study"] = dict(study, statements=items, readings=readings)
    out = make_report.Output(outdir)
    out.write_text("summary.json", json.dumps(summary, indent=1, sort_keys=True,
                                              default=make_report._json))
    out.write_text("drops.csv", drop_table_csv(events))
    out.write_text("README.md", page(summary, study, items, note, why, readings))
    return summary, unexpected


def main(argv=None):
    ap = argparse.ArgumentParser(description="Publish a campaign folder as the paper study: "
                                 "figures, summary.json, drops.csv and the statements page.")
    ap.add_argument("dir", help="campaign folder holding campaign.db")
    ap.add_argument("--out", required=True, help="output folder, e.g. docs/paper-study")
    ap.add_argument("--log", help="the campaign's log (stderr of every `campaign run/resume`): "
                    "the wall time of all its attempts, not only the last ones the database has")
    ap.add_argument("--note", help="a Markdown file: how the run was made (machine, sessions, "
                    "load), set at the end of the page")
    ap.add_argument("--regime-map", help="a regime map's regime_map.csv (`campaign report` of a "
                    "regime-map study, e.g. docs/regime-map/regime_map.csv): its cells are the "
                    "evidence for the regime statements, with its choices.csv where one is beside it")
    a = ap.parse_args(argv)
    try:
        summary, unexpected = publish(a.dir, a.out, a.log, a.note, a.regime_map)
    except BadInput as e:
        sys.stderr.write("paper_study.py: %s\n" % e)
        return 2
    items = summary["study"]["statements"]
    print("paper study: %s (%d statements: %d agree, %d differ)" % (
        os.path.join(a.out, "README.md"), len(items),
        sum(s["verdict"] == "agrees" for s in items),
        sum(s["verdict"] == "differs" for s in items)))
    if unexpected:
        sys.stderr.write("paper_study.py: %d figure(s) failed: %s\n"
                         % (len(unexpected), "; ".join(unexpected)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
