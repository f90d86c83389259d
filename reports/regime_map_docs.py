"""The regime map's page data from several studies of references only: the reduced grid (in
parts, as campaign folders or as regime_map.csv files written before), the repeats of its
borderline cells with other packings, the paper-size cells that decide, and the same cells
with one choice the paper leaves open changed.

    python3 reports/regime_map_docs.py --out docs/regime-map \\
        --grid docs/regime-map/regime_map.csv --grid runs/regime_map_reduced_slow \\
        --repeat 2=runs/seed2_high --repeat 3=runs/seed3_high ... \\
        --paper-size runs/regime_map_paper_fast --paper-repeat 2=runs/paper_seed2_40 ... \\
        --choice gouge3=runs/choice_gouge3 --choice-repeat gouge3:2=runs/choice_gouge3_seed2 ...

Writes into --out: regime_map.csv (the reduced grid's cells, seed 1, as `campaign report`
writes them: what reports/paper_causes.py reads), repeats.csv (the repeats' cells, a `source`
column naming the packing), three_packings.csv (each repeated cell: its class per packing and
the class read from the three by the rule of docs/regime-map/README.md),
regime_map_paper_size.csv (seed 1) with paper_repeats.csv and paper_three_packings.csv beside
it when paper-size cells are repeated, choices.csv (each choice's cells beside the map's class
there, and where the stick-slip boundary lies at each speed with and without the choice) with
choice_repeats.csv, regime_map.png/.svg and regime_map_paper_size.png/.svg (repeated cells in
their three-packing class); prints the Markdown tables of the page. The classes are the C++
measure's (`campaign query DIR regimes`); nothing is reclassified here.
"""
import argparse
import collections
import csv
import io
import os
import subprocess
import sys
import types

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


def boundary(cells):
    """Where stick-slip begins along σn among cells of one speed: (the highest σn below it, the
    lowest σn from which every cell stick-slips), None for an open side; and whether a cell
    below it stick-slips too (the classes are then not ordered by σn)."""
    ordered = sorted(cells, key=lambda c: c["pressure_mpa"])
    first = len(ordered)
    while first > 0 and ordered[first - 1]["class"] == "stick-slip":
        first -= 1
    below = ordered[first - 1]["pressure_mpa"] if first > 0 else None
    above = ordered[first]["pressure_mpa"] if first < len(ordered) else None
    ordered_by_sigma = all(c["class"] != "stick-slip" for c in ordered[:first])
    return below, above, ordered_by_sigma


def describe_boundary(b):
    below, above, ordered_by_sigma = b
    if above is None:
        text = "above %g MPa" % below
    elif below is None:
        text = "at or below %g MPa" % above
    else:
        text = "between %g and %g MPa" % (below, above)
    return text if ordered_by_sigma else text + " (a stick-slip cell below it)"


def compare_choices(choices, mapped):
    """Per choice and speed: its cells beside the map's (`mapped`: key -> the map's cell, in
    its three-packing class where repeated) and the boundary with and without the choice over
    the same pressures. Rows for choices.csv."""
    rows = []
    for name, cells in choices:
        for v in sorted({c["velocity"] for c in cells}):
            mine = [c for c in cells if c["velocity"] == v]
            theirs = [mapped[key(c)] for c in mine if key(c) in mapped]
            if len(theirs) < len(mine):
                sys.exit("regime_map_docs: choice %s has a cell the map lacks" % name)
            was, now = boundary(theirs), boundary(mine)
            for c, m in zip(mine, theirs):
                rows.append(dict(for_csv(c), choice=name, map_class=m["class"],
                                 mu_spread=c["mu_p95"] - c["mu_p5"],
                                 map_boundary=describe_boundary(was),
                                 boundary=describe_boundary(now),
                                 moved=int(was[:2] != now[:2])))
    return rows


CHOICE_COLUMNS = ["choice", "pressure_mpa", "velocity", "class", "map_class", "slips",
                  "slip_rate", "slip_rate_se", "k_jump", "k_jump_log_se", "mu_spread",
                  "mu_spread_se", "sigma_p5_mpa", "sigma_p95_mpa", "borderline",
                  "borderline_rules", "packings", "map_boundary", "boundary", "moved"]


def jump_and_ring(c):
    """A cell's median K jump as the tables print it, and its ring (the rules it is borderline
    on), if any."""
    k = "%.0f×" % c["k_jump"] if c["k_jump"] == c["k_jump"] else "no slip"
    ring = " ringed: %s" % c["borderline_rules"].replace(",", ", ") if c["borderline"] else ""
    return k, ring


def choice_cell(r):
    k, ring = jump_and_ring(r)
    seeds = "; packings: %s" % r["packings"] if r.get("packings") else ""
    return "%s (%d; %s; spread %.3f%s)%s" % (r["class"], r["slips"], k, r["mu_spread"], seeds,
                                             ring)


def markdown_choices(rows):
    """The choices' table: per speed, the map's classes over the same cells, then each choice's
    cells (class; slips; median K jump; μ's p5–p95 spread) and where stick-slip begins."""
    pressures = sorted({r["pressure_mpa"] for r in rows})
    lines = ["| choice | V | " + " | ".join("σn = %g MPa" % p for p in pressures) +
             " | stick-slip |", "| --- | --- |" + " --- |" * (len(pressures) + 1)]
    groups = collections.OrderedDict()
    for r in rows:
        groups.setdefault(r["velocity"], collections.OrderedDict()).setdefault(
            r["choice"], {})[r["pressure_mpa"]] = r
    for v, by_choice in groups.items():
        mapped = {p: r["map_class"] for c in by_choice.values() for p, r in c.items()}
        where = describe_boundary(boundary([{"pressure_mpa": p, "class": c}
                                            for p, c in mapped.items()]))
        lines.append("| the map | %g | %s | %s |" % (v, " | ".join(
            mapped.get(p, "—") for p in pressures), where))
        for name, by_p in by_choice.items():
            cells = [choice_cell(by_p[p]) if p in by_p else "—" for p in pressures]
            one = next(iter(by_p.values()))
            where = one["boundary"] + (", moved" if one["moved"] else ", as on the map")
            lines.append("| %s | %g | %s | %s |" % (name, v, " | ".join(cells), where))
    return "\n".join(lines) + "\n"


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
            k, ring = jump_and_ring(c)
            row.append("%s (%d; %s)%s" % (c["class"], c["slips"], k, ring))
        lines.append("| %g | " % p + " | ".join(row) + " |")
    return "%s\n\n%s\n" % (title, "\n".join(lines))


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="folder for the page's files")
    ap.add_argument("--grid", action="append", default=[], help="the reduced grid (seed 1): a "
                    "campaign folder or a regime_map.csv; repeatable")
    ap.add_argument("--repeat", action="append", default=[], metavar="SEED=DIR",
                    help="a repeat of borderline cells with packing SEED; repeatable")
    ap.add_argument("--paper-size", action="append", default=[], help="paper-size cells")
    ap.add_argument("--paper-repeat", action="append", default=[], metavar="SEED=DIR",
                    help="a repeat of borderline paper-size cells with packing SEED; repeatable")
    ap.add_argument("--choice", action="append", default=[], metavar="NAME=DIR",
                    help="the map's cells with one choice changed; repeatable (one NAME in "
                    "several folders makes one set of cells)")
    ap.add_argument("--choice-repeat", action="append", default=[], metavar="NAME:SEED=DIR",
                    help="a choice's borderline cells with packing SEED; repeatable")
    ap.add_argument("--campaign", default="build/bin/campaign", help="the campaign program")
    return ap.parse_args(argv)


def named_sources(specs, what):
    """NAME=DIR arguments as (NAME, DIR) pairs."""
    pairs = []
    for spec in specs:
        name, _, folder = spec.partition("=")
        if not name or not folder:
            sys.exit("regime_map_docs: --%s %r: expected NAME=DIR" % (what, spec))
        pairs.append((name, folder))
    return pairs


def repeated_cells(specs, what, campaign):
    """SEED=DIR arguments as key -> seed -> cell, each cell's source naming its packing."""
    repeats = collections.defaultdict(dict)
    for seed, folder in named_sources(specs, what):
        for c in cells_of(folder, campaign):
            c["source"] = "seed %s" % seed
            repeats[key(c)][seed] = c
    return repeats


def load(a):
    """What the arguments name: the grid and the paper-size cells (key -> cell, seed 1), their
    repeats (key -> seed -> cell), the choices ((name, cells) in the order given, a cell repeated
    with other packings in its three-packing class) and the choices' repeated cells."""
    grid = {key(c): c for src in a.grid for c in cells_of(src, a.campaign)}
    repeats = repeated_cells(a.repeat, "repeat", a.campaign)
    paper = {key(c): c for src in a.paper_size for c in cells_of(src, a.campaign)}
    paper_repeats = repeated_cells(a.paper_repeat, "paper-repeat", a.campaign)
    choices = collections.OrderedDict()  # a choice may come in several folders
    for name, folder in named_sources(a.choice, "choice"):
        choices.setdefault(name, []).extend(cells_of(folder, a.campaign))
    choice_repeats = collections.defaultdict(lambda: collections.defaultdict(dict))
    for spec, folder in named_sources(a.choice_repeat, "choice-repeat"):
        name, _, seed = spec.partition(":")
        if name not in choices or not seed:
            sys.exit("regime_map_docs: --choice-repeat %s: expected NAME:SEED=DIR with NAME "
                     "a --choice" % spec)
        for c in cells_of(folder, a.campaign):
            c["source"], c["choice"] = "seed %s" % seed, name
            choice_repeats[name][key(c)][seed] = c
    # each choice's cells, repeated ones in their three-packing class
    choices = [(name, combine({key(c): c for c in cells}, choice_repeats.get(name, {}))[0])
               for name, cells in choices.items()]
    repeated = [c for r in choice_repeats.values() for by_seed in r.values()
                for c in by_seed.values()]
    return types.SimpleNamespace(grid=grid, repeats=repeats, paper=paper,
                                 paper_repeats=paper_repeats, choices=choices,
                                 choice_repeats=repeated)


def combine(grid, repeats):
    """The grid's cells with each repeated cell in its three-packing class, and the table of
    the repeated cells' classes per packing."""
    combined, table = [], []
    for k, c in sorted(grid.items()):
        m = dict(c)
        others = repeats.get(k, {})
        if others:
            classes = [c["class"]] + [others[s]["class"] for s in sorted(others)]
            m["class"], m["borderline"] = three_packings(classes)
            m["borderline_rules"] = "packings" if m["borderline"] else ""
            m["packings"] = " / ".join(classes)
            table.append({"pressure_mpa": c["pressure_mpa"], "velocity": c["velocity"],
                          "seed_1": c["class"],
                          **{"seed_%s" % s: others[s]["class"] for s in sorted(others)},
                          "class": m["class"], "still_borderline": int(m["borderline"])})
        combined.append(m)
    return combined, table


def draw_maps(out, combined, paper):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rings = {"regime_map": "split 2 to 1 over 3 packings, or borderline (%d)",
             "regime_map_paper_size": "borderline (%d)"}
    for cells, name in ((combined, "regime_map"), (paper, "regime_map_paper_size")):
        if not cells:
            continue
        fig, _ = regime_map.draw(cells, plt, rings[name])
        for ext in ("png", "svg"):
            fig.savefig(os.path.join(out, "%s.%s" % (name, ext)), dpi=110)
        plt.close(fig)


def write_repeats(out, name, repeats, table):
    """A set of repeats (key -> seed -> cell) as NAME.csv, and their classes per packing."""
    write_csv(os.path.join(out, name + ".csv"),
              [for_csv(c) for r in repeats.values() for c in r.values()], regime_map.CSV_COLUMNS)
    seeds = sorted({s for r in repeats.values() for s in r})
    write_csv(os.path.join(out, name.replace("repeats", "three_packings") + ".csv"), table,
              ["pressure_mpa", "velocity", "seed_1"] + ["seed_%s" % s for s in seeds] +
              ["class", "still_borderline"])


def main(argv=None):
    a = parse_args(argv)
    src = load(a)
    combined, table = combine(src.grid, src.repeats)
    paper, paper_table = combine(src.paper, src.paper_repeats)
    choice_rows = compare_choices(src.choices, {key(c): c for c in combined})

    os.makedirs(a.out, exist_ok=True)
    for cells, name in ((list(src.grid.values()), "regime_map.csv"),
                        (list(src.paper.values()), "regime_map_paper_size.csv")):
        if cells:
            with open(os.path.join(a.out, name), "w") as f:
                f.write(regime_map.table_csv([for_csv(c) for c in cells]))
    write_repeats(a.out, "repeats", src.repeats, table)
    if src.paper_repeats:
        write_repeats(a.out, "paper_repeats", src.paper_repeats, paper_table)
    if choice_rows:
        write_csv(os.path.join(a.out, "choices.csv"), choice_rows, CHOICE_COLUMNS)
    if src.choice_repeats:
        write_csv(os.path.join(a.out, "choice_repeats.csv"),
                  [for_csv(c) for c in src.choice_repeats], ["choice"] + regime_map.CSV_COLUMNS)
    draw_maps(a.out, combined, paper)

    speeds = sorted({c["velocity"] for c in combined})
    print(markdown_grid(combined, speeds, "Reduced grid (repeated cells in their three-packing "
                                          "class):"))
    if paper:
        print(markdown_grid(paper, sorted({c["velocity"] for c in paper}),
                            "Paper size (repeated cells in their three-packing class):"))
    if choice_rows:
        print("One choice changed, beside the map:\n")
        print(markdown_choices(choice_rows))
    for r in table + paper_table:
        print(r)


if __name__ == "__main__":
    main()
