"""The fidelity ladder's numbers: how far a cheaper model's drop table lies from the
full model's, in units of the natural spread, and what the model cost.

`campaign compare FULL MODEL --seeds S2 S3 ... --format json` gives, per (pressure, amplitude,
measure), the medians over the vibration times of both and `diff_over_sqrt2_spread`: the
difference over sqrt(2) x the spread of that median across the seed folders (the spread of a
difference of two draws). A model's error is the median of |that| over every cell with a finite
value; 1 means "as far as another packing of the same model would be". The seeds' own errors
(each seed against the full model) draw the band a difference must leave to matter.
"""

import json
import math
import os
import subprocess

import numpy as np

import campaign_data  # noqa: F401  puts the package gouge on the path
import gouge


def _finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


def error(rows):
    """Median |difference / (sqrt2 x spread)| over the compare rows with a finite value, the share
    of those above 1, their count, and the same median per measure."""
    z = [abs(r["diff_over_sqrt2_spread"]) for r in rows if _finite(r.get("diff_over_sqrt2_spread"))]
    by = {}
    for r in rows:
        if _finite(r.get("diff_over_sqrt2_spread")):
            by.setdefault(r["measure"], []).append(abs(r["diff_over_sqrt2_spread"]))
    return {
        "error": float(np.median(z)) if z else float("nan"),
        "beyond_spread": float(np.mean(np.asarray(z) > 1.0)) if z else float("nan"),
        "cells": len(z),
        "by_measure": {m: float(np.median(v)) for m, v in sorted(by.items())},
    }


def cost(run_rows):
    """Particle-steps and core seconds of a campaign from its runs (dicts with steps, particles
    and seconds; a run without them counts 0)."""
    ps = sum(float(r["steps"]) * float(r["particles"]) for r in run_rows
             if r.get("steps") is not None and r.get("particles") is not None)
    s = sum(float(r["seconds"]) for r in run_rows if r.get("seconds") is not None)
    return {"particle_steps": ps, "core_seconds": s}


def campaign_output(campaign, *args):
    """stdout of `campaign ARGS...`; RuntimeError naming the subcommand and its last error line."""
    r = subprocess.run([campaign] + list(args), capture_output=True, text=True)
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
        raise RuntimeError("campaign %s: %s" % (" ".join(args[:2]), last))
    return r.stdout


def point(campaign, name, kind, folder, full_folder, seed_folders):
    """One model of the chart: its cost from its runs table and, unless it is the full model
    itself, its error against the full model in units of the seed spread."""
    p = {"name": name, "kind": kind, "folder": folder}
    p.update(cost(gouge.Campaign(folder).records("runs")))
    if kind == "full":
        p.update({"error": 0.0, "beyond_spread": 0.0, "cells": 0, "by_measure": {}, "rows": []})
        return p
    rows = json.loads(campaign_output(campaign, "compare", full_folder, folder, "--seeds",
                                      *seed_folders, "--format", "json"))
    p.update(error(rows))
    p["rows"] = rows
    return p


def write(points, out, full, failures=()):
    """OUT/ladder.json (every number and compare row), ladder.md (the table, failures listed
    under it) and fig_error_vs_cost.png/.svg; each file complete or absent. Returns the table."""
    os.makedirs(out, exist_ok=True)
    tmp = os.path.join(out, "ladder.json.tmp")
    with open(tmp, "w") as f:
        json.dump({"full": full, "points": points, "failures": list(failures)}, f, indent=1)
    os.replace(tmp, os.path.join(out, "ladder.json"))
    table = markdown(points)
    if failures:
        table += "\nFailed: " + "; ".join(failures) + "\n"
    with open(os.path.join(out, "ladder.md.tmp"), "w") as f:
        f.write(table)
    os.replace(os.path.join(out, "ladder.md.tmp"), os.path.join(out, "ladder.md"))
    chart(points, os.path.join(out, "fig_error_vs_cost"))
    return table


def seed_band(points):
    """(lowest, highest) error of the seed points, or None without two of them."""
    e = [p["error"] for p in points if p["kind"] == "seed" and _finite(p["error"])]
    return (min(e), max(e)) if len(e) >= 2 else None


def markdown(points):
    """The ladder as a Markdown table, one row per model, the full model first."""
    full = next((p for p in points if p["kind"] == "full"), None)
    lines = [
        "| model | kind | particle-steps | cost vs full | core s | error (median \\|Δ\\|/(√2 σ_seed)) "
        "| cells beyond σ | cells |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for p in points:
        rel = p["particle_steps"] / full["particle_steps"] if full and full["particle_steps"] else float("nan")
        err = "0 (itself)" if p["kind"] == "full" else "%.2f" % p["error"]
        beyond = "" if p["kind"] == "full" else "%.0f %%" % (100 * p["beyond_spread"])
        cells = "" if p["kind"] == "full" else str(p["cells"])
        lines.append("| %s | %s | %.3g | %.2f | %.0f | %s | %s | %s |" % (
            p["name"], p["kind"], p["particle_steps"], rel, p["core_seconds"], err, beyond, cells))
    return "\n".join(lines) + "\n"


def chart(points, path_base):
    """Error against cost, one point per model, the seeds' errors as a grey band; writes
    path_base.png and path_base.svg."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    band = seed_band(points)
    if band:
        ax.axhspan(0, band[1], color="0.85", label="another packing (seeds: up to %.2f)" % band[1])
    ax.axhline(1.0, color="0.5", ls=":", lw=1)
    colors = {"full": "k", "seed": "0.45", "rung": "tab:blue"}
    for p in points:
        y = 0.0 if p["kind"] == "full" else p["error"]
        if not _finite(y):
            continue
        ax.plot(p["particle_steps"], y, "o", color=colors.get(p["kind"], "tab:blue"))
        ax.annotate(p["name"], (p["particle_steps"], y), textcoords="offset points", xytext=(5, 4),
                    fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel("cost of the whole study (particle-steps)")
    ax.set_ylabel("error of the drop table\nmedian |Δ| / (√2 σ_seed)")
    ax.set_ylim(bottom=0)
    ax.set_title("Fidelity ladder: error against cost")
    if band:
        ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        tmp = "%s.tmp.%s" % (path_base, ext)
        fig.savefig(tmp, dpi=120, format=ext)
        os.replace(tmp, "%s.%s" % (path_base, ext))
    plt.close(fig)
