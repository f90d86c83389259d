"""The regime map's page data from several studies of references only: the reduced grid (in
parts, as campaign folders or as regime_map.csv files written before), the repeats of its
borderline cells with other packings, and the paper-size cells that decide.

    python3 reports/regime_map_docs.py --out docs/regime-map \\
        --grid docs/regime-map/regime_map.csv --grid runs/regime_map_reduced_slow \\
        --repeat 2=runs/seed2_high --repeat 3=runs/seed3_high ... \\
        --paper-size runs/regime_map_paper_fast

Writes into --out: regime_map.csv (the reduced grid's cells, seed 1, as `campaign report`
writes them: what reports/paper_causes.py reads), repeats.csv (the repeats' cells, a `source`
column naming the packing), three_packings.csv (each repeated cell: its class per packing and
the class read from the three by the rule of docs/regime-map/README.md),
regime_map_paper_size.csv, regime_map.png/.svg (the reduced grid, repeated cells in their
three-packing class) and regime_map_paper_size.png/.svg; prints the Markdown tables of the
page. The classes are the C++ measure's (`campaign query DIR regimes`); nothing is
reclassified here.
"""
import argparse
import collections
import csv
import io
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from reports import regime_map  # noqa: E402

NUMERIC = ["pressure_mpa", "velocity", "drive_distance", "slips", "slip_rate", "slip_rate_se",
           "k_jump", "k_jump_log_se", "mu_p5", "mu_p50", "mu_p95", "mu_spread_se",
           "sigma_p5_mpa", "sigma_p95_mpa", "borderline"]


def parse_rows(text):
    rows = []
    for r in csv.DictReader(io.StringIO(text)):
        if r.get("source", "this study") not in ("this study", ""):
            continue  # the paper's points, redrawn by regime_map.draw
        flag = r.get("borderline", "")
        for k in NUMERIC:
            v = r.get(k, "")
            r[k] = float(v) if v not in ("", None) and k != "borderline" else float("nan")
        r["borderline"] = flag in ("1", "1.0", "True", "true")
        rows.append(r)
    return rows


def cells_of(source, campaign):
    """The cells of a regime_map.csv file, or of a campaign folder's regimes table."""
    if os.path.isfile(source):
        with open(source) as f:
            return parse_rows(f.read())
    out = subprocess.run([campaign, "query", source, "regimes", "--format", "csv"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("regime_map_docs: %s: %s" % (source, out.stderr.strip()))
    return parse_rows(out.stdout)


def for_csv(c):
    """A cell as `campaign query` writes it: counts and flags as integers."""
    out = dict(c)
    out["borderline"] = int(bool(c["borderline"]))
    if c["slips"] == c["slips"]:
        out["slips"] = int(c["slips"])
    return out


def key(c):
    return (round(c["pressure_mpa"], 9), round(c["velocity"], 12))


def three_packings(classes):
    """The class read from the packings' classes: the one at least two give; transitional when
    all three differ. Borderline when the majority is two to one."""
    counts = collections.Counter(classes)
    cls, n = counts.most_common(1)[0]
    if n < 2:
        return "transitional", True
    return cls, n < len(classes)


def write_csv(path, rows, columns):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow(r)


def markdown_grid(cells, speeds, title):
    by = {key(c): c for c in cells}
    pressures = sorted({c["pressure_mpa"] for c in cells}, reverse=True)
    lines = ["| σn (MPa) | " + " | ".join("V = %g" % v for v in speeds) + " |",
             "| --- |" + " --- |" * len(speeds)]
    for p in pressures:
        row = []
        for v in speeds:
            c = by.get((round(p, 9), round(v, 12)))
            if c is None:
                row.append("—")
                continue
            k = "%.0f×" % c["k_jump"] if c["k_jump"] == c["k_jump"] else "no slip"
            ring = " ringed: %s" % c["borderline_rules"].replace(",", ", ") if c["borderline"] \
                else ""
            row.append("%s (%d; %s)%s" % (c["class"], c["slips"], k, ring))
        lines.append("| %g | " % p + " | ".join(row) + " |")
    return "%s\n\n%s\n" % (title, "\n".join(lines))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="folder for the page's files")
    ap.add_argument("--grid", action="append", default=[], help="the reduced grid (seed 1): a "
                    "campaign folder or a regime_map.csv; repeatable")
    ap.add_argument("--repeat", action="append", default=[], metavar="SEED=DIR",
                    help="a repeat of borderline cells with packing SEED; repeatable")
    ap.add_argument("--paper-size", action="append", default=[], help="paper-size cells")
    ap.add_argument("--campaign", default="build/bin/campaign", help="the campaign program")
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = {}
    for src in a.grid:
        for c in cells_of(src, a.campaign):
            grid[key(c)] = c
    repeats = collections.defaultdict(dict)
    for spec in a.repeat:
        seed, _, folder = spec.partition("=")
        for c in cells_of(folder, a.campaign):
            c["source"] = "seed %s" % seed
            repeats[key(c)][seed] = c
    paper = []
    for src in a.paper_size:
        for c in cells_of(src, a.campaign):
            paper.append(c)

    combined, table = [], []
    for k, c in sorted(grid.items()):
        m = dict(c)
        others = repeats.get(k, {})
        if others:
            classes = [c["class"]] + [others[s]["class"] for s in sorted(others)]
            m["class"], m["borderline"] = three_packings(classes)
            m["borderline_rules"] = "packings" if m["borderline"] else ""
            table.append({"pressure_mpa": c["pressure_mpa"], "velocity": c["velocity"],
                          "seed_1": c["class"],
                          **{"seed_%s" % s: others[s]["class"] for s in sorted(others)},
                          "class": m["class"], "still_borderline": int(m["borderline"])})
        combined.append(m)

    os.makedirs(a.out, exist_ok=True)
    for cells, name in ((list(grid.values()), "regime_map.csv"),
                        (paper, "regime_map_paper_size.csv")):
        if cells:
            with open(os.path.join(a.out, name), "w") as f:
                f.write(regime_map.table_csv([for_csv(c) for c in cells]))
    write_csv(os.path.join(a.out, "repeats.csv"),
              [for_csv(c) for r in repeats.values() for c in r.values()], regime_map.CSV_COLUMNS)
    seeds = sorted({s for r in repeats.values() for s in r})
    write_csv(os.path.join(a.out, "three_packings.csv"), table,
              ["pressure_mpa", "velocity", "seed_1"] + ["seed_%s" % s for s in seeds] +
              ["class", "still_borderline"])
    rings = {"regime_map": "split 2 to 1 over 3 packings, or borderline (%d)",
             "regime_map_paper_size": "borderline (%d)"}
    for cells, name in ((combined, "regime_map"), (paper, "regime_map_paper_size")):
        if not cells:
            continue
        fig, _ = regime_map.draw(cells, plt, rings[name])
        for ext in ("png", "svg"):
            fig.savefig(os.path.join(a.out, "%s.%s" % (name, ext)), dpi=110)
        plt.close(fig)
    speeds = sorted({c["velocity"] for c in combined})
    print(markdown_grid(combined, speeds, "Reduced grid (repeated cells in their three-packing "
                                          "class):"))
    if paper:
        print(markdown_grid(paper, sorted({c["velocity"] for c in paper}), "Paper size:"))
    for r in table:
        print(r)


if __name__ == "__main__":
    main()
