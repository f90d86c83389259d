"""What each statement of the paper that a campaign does not reproduce comes from: the statement's
own rule applied to the campaign's readings (`campaign query DIR mu-readings | rs-groups |
energy-exponents`, docs/reference/database.md) and, for the regimes, to a regime map's cells
(its regime_map.csv).

`causes(items, readings, regime_cells, velocity)` gives {topic: text} for the statements whose
verdict is "differs". A text starts with its finding: a reading that satisfies the statement's
rule is its measured cause; where none does, the text starts "Not reproduced with the paper's
constants" and gives the evidence. Statements whose measure has no reading beside it (the K
jumps, the persistent deficit, the drop's growth) are said to be not traced.
"""

import csv

from reports.make_report import finite as _finite

NOT_REPRODUCED = "Not reproduced with the paper's constants"
NOT_TRACED = ("Not traced: no reading beside the stored measures bears on this statement; its "
              "measure and rule are in the row above")
# The readings of mu (mu-readings' `reading`), as a sentence names them.
MU_LABEL = {"driver": "the driver's own", "mean_normal": "over the mean of both blocks'",
            "substrate": "the substrate's", "sum_normal": "over the sum of both blocks'"}
# The backgrounds K_0 of E the paper describes: "the background value of K_tot in the reference".
PAPER_BACKGROUNDS = ("steady", "before")
REGIME_COLUMNS = ("pressure_mpa", "velocity", "class", "slips", "drive_distance", "k_jump")


# --- the rules the statements and their causes share ---------------------------------------------

def exponent_agrees(b, b_err):
    """E ∝ Δτ²: |b − 2| ≤ max(3 standard errors, 0.2)."""
    return abs(b - 2.0) <= max(3 * b_err, 0.2)


def rs_agrees(medians, floor):
    """R_s: every median excess at A ≤ 1e-6 within the floor, every one at A ≥ 6e-6 above 10 ×
    the floor; None when neither side has an amplitude. medians: {A: median excess}."""
    small = [m for a, m in medians.items() if a <= 1e-6]
    large = [m for a, m in medians.items() if a >= 6e-6]
    if not small and not large:
        return None
    return all(m <= floor for m in small) and all(m > 10 * floor for m in large)


# --- helpers -------------------------------------------------------------------------------------

def _same(a, b):
    if _finite(a) and _finite(b):
        return abs(a - b) <= 1e-9 * max(1.0, abs(b))
    return a == b


def _span(values, form="%.2g"):
    lo, hi = min(values), max(values)
    return form % lo if form % lo == form % hi else (form + "–" + form) % (lo, hi)


# --- mu ------------------------------------------------------------------------------------------

def mu_cause(basis, readings, velocity):
    p, (lo, hi) = basis["pressure"], basis["range"]
    rows = [r for r in readings["mu"] if _same(r.get("pressure_mpa"), p)
            and (r.get("velocity") is None or _same(r["velocity"], velocity))]
    steady = [r for r in rows if r["phase"] == "steady"]
    measured = [r for r in steady if r.get("supported") and _finite(r.get("p5"))
                and _finite(r.get("p95"))]
    if not measured:
        return None
    inside = [r for r in measured if lo <= r["p5"] and r["p95"] <= hi]
    if inside:
        return ("Measured cause: the reading %s, which the paper's definition admits, lies in "
                "%.1f–%.1f." % ("; ".join(_mu_cell(r, lo, hi) for r in inside), lo, hi))
    text = ["%s. No reading of μ that the paper's definition (\"the shear stress of the granular "
            "layer divided by its confining stress\") admits lies in %.1f–%.1f in steady state: "
            "%s." % (NOT_REPRODUCED, lo, hi, "; ".join(_mu_cell(r, lo, hi) for r in measured))]
    empty = [r["reading"] for r in steady if r.get("supported") and r not in measured]
    if empty:
        text.append("Without samples (run files older than version 5): %s." % ", ".join(empty))
    for r in steady:
        if r["reading"] == "sum_normal" and _finite(r.get("p5")):
            text.append("τ %s normal stresses, half the mean's reading by arithmetic, %s; the "
                        "definition divides by one confining stress." % (
                            MU_LABEL["sum_normal"], _where(r, lo, hi)))
    for r in rows:
        if r["phase"] == "loading" and r["reading"] == "driver" and _finite(r.get("in_range")):
            text.append("From the start of shear to μ's largest value (%.3g–%.3g t0), μ %s." % (
                r["t_begin"], r["t_end"],
                "spends %.0f %% of its samples in 0.1–0.3" % (100 * r["in_range"])
                if r["in_range"] > 0 else "never enters 0.1–0.3"))
    text.append("With the same constants ESyS-Particle sheared this scene (Lx = 24, 40 MPa, "
                "V = 0.2) at μ 0.47, as gouge did ([regimes.md §8](../regimes.md#8-cross-check-"
                "against-esys-particle-the-papers-code)); no choice the paper leaves open (damping, "
                "ESyS-Particle's conventions, gouge thickness, roughness, preparation) brought μ "
                "below 0.39 at paper size ([§10](../regimes.md#10-the-table-of-choices-at-paper-"
                "size-measured)).")
    return " ".join(text)


def _where(r, lo, hi):
    if lo <= r["p5"] and r["p95"] <= hi:
        place = "inside %.1f–%.1f" % (lo, hi)
    elif r["p5"] > hi:
        place = "above %.1f" % hi
    elif r["p95"] < lo:
        place = "below %.1f" % lo
    else:
        place = "across the edge of %.1f–%.1f" % (lo, hi)
    return "lies %s (p5–p95 %.3f–%.3f)" % (place, r["p5"], r["p95"])


def _mu_cell(r, lo, hi):
    return "%s, mean %.3f, %s" % (MU_LABEL.get(r["reading"], r["reading"]), r["mean"],
                                  _where(r, lo, hi))


# --- the regimes ---------------------------------------------------------------------------------

def _listed(items):
    """'a', 'a and b', 'a, b and c'."""
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def choices_sentence(rows, paper_class):
    """What one choice the paper leaves open, changed at the map's cells that decide, does to
    the classes there (rows of the regime map's choices.csv, reports/regime_map_docs.py)."""
    names = list(dict.fromkeys(r["choice"] for r in rows))
    pressures = sorted({r["pressure_mpa"] for r in rows})
    speeds = sorted({r["velocity"] for r in rows})
    hits = [r for r in rows if r["class"] == paper_class]
    moved = list(dict.fromkeys("%s (stick-slip %s)" % (r["choice"], r["boundary"])
                               for r in rows if r["moved"]))
    kept = {}  # the map's boundary over a kept choice's cells -> the choices
    for n in names:
        mine = [r for r in rows if r["choice"] == n]
        if not any(r["moved"] for r in mine):
            kept.setdefault(mine[0]["map_boundary"], []).append(n)
    text = ["With one choice the paper leaves open changed at the map's cells that decide "
            "(σn = %s MPa, V = %s; %s), %d of their %d cells %s %s." % (
                _listed("%g" % p for p in pressures), _listed("%g" % v for v in speeds),
                _listed(names), len(hits), len(rows),
                "is" if len(hits) == 1 else "are", paper_class)]
    if kept:
        text.append("The stick-slip boundary there stays %s." % "; ".join(
            "%s with %s" % (where, _listed(who)) for where, who in kept.items()))
    if moved:
        text.append("It moves with %s." % _listed(moved))
    return " ".join(text)


def regime_cause(basis, velocity, cells, choices=None):
    p, paper_class = basis["pressure"], basis["paper_class"]
    study = [c for c in cells or [] if c.get("source", "this study") != "paper"]
    here = [c for c in study if _same(c["pressure_mpa"], p) and _same(c["velocity"], velocity)]
    if not here:
        return ("%s at this campaign's speed; no regime map with a cell at %g MPa and V = %g was "
                "given (`--regime-map`)." % (NOT_REPRODUCED, p, velocity))
    c = here[0]
    cell = ("On the regime map (its reduced scene) the layer at %g MPa and V = %g is %s: %d slips "
            "over D = %g L0, bursts of K %.0f× the bulk background%s." % (
                p, velocity, c["class"], c["slips"], c["drive_distance"], c["k_jump"],
                " (borderline)" if c.get("borderline") else ""))
    if c["class"] == paper_class:
        return ("The regime map's layer reproduces the paper's %s here and this campaign's does "
                "not; what differs between the two layers (size, drive distance) has not been "
                "measured apart. %s" % (paper_class, cell))
    same_v = sorted((x for x in study if _same(x["velocity"], velocity)),
                    key=lambda x: x["pressure_mpa"])
    classes = sorted({x["class"] for x in study})
    return " ".join(part for part in [
        "%s: no cell of the regime map is %s at V = %g." % (NOT_REPRODUCED, paper_class, velocity)
        if not [x for x in same_v if x["class"] == paper_class] else NOT_REPRODUCED + ".",
        cell,
        "At V = %g the map's classes by σn: %s." % (velocity, ", ".join(
            "%g MPa %s" % (x["pressure_mpa"], x["class"]) for x in same_v)),
        "Over its %d cells (σn %g–%g MPa, V %g–%g) it has %s." % (
            len(study), min(x["pressure_mpa"] for x in study),
            max(x["pressure_mpa"] for x in study), min(x["velocity"] for x in study),
            max(x["velocity"] for x in study), ", ".join(
                "%d %s" % (sum(x["class"] == k for x in study), k) for k in classes)),
        choices_sentence(choices, paper_class) if choices else "",
        "([the map](../regime-map/README.md))"] if part)


def read_regime_choices(path):
    """The rows of a regime map's choices.csv (reports/regime_map_docs.py) as dicts; ValueError
    when a column the causes read is missing."""
    columns = ("choice", "pressure_mpa", "velocity", "class", "map_boundary", "boundary", "moved")
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        missing = [k for k in columns if k not in (reader.fieldnames or [])]
        if missing:
            raise ValueError("no column %s" % ", ".join(missing))
        rows = [dict(r) for r in reader]
    for r in rows:
        r["pressure_mpa"], r["velocity"] = float(r["pressure_mpa"]), float(r["velocity"])
        r["moved"] = r["moved"] in ("1", "true", "True")
    return rows


def read_regime_cells(path):
    """The cells of a regime_map.csv (`campaign report` of a regime-map study) as dicts;
    ValueError when a column the causes read is missing."""
    out = []
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        missing = [k for k in REGIME_COLUMNS if k not in (reader.fieldnames or [])]
        if missing:
            raise ValueError("no column %s" % ", ".join(missing))
        for r in reader:
            cell = dict(r)
            for k in ("pressure_mpa", "velocity", "drive_distance", "k_jump"):
                cell[k] = float(r[k]) if r[k] not in (None, "") else float("nan")
            cell["slips"] = int(float(r["slips"])) if r["slips"] else 0
            cell["borderline"] = r.get("borderline") in ("1", "true", "True")
            out.append(cell)
    return out


# --- E: its threshold and its exponent -----------------------------------------------------------

def _energy_rows(readings, p, selection, spans=("W",)):
    return [r for r in readings["energy"] if _same(r.get("pressure_mpa"), p)
            and r.get("selection") == selection and r.get("span") in spans
            and r.get("thickness") == "blocks"]


def threshold_cause(basis, readings):
    p, bound = basis["pressure"], basis["bound"]
    rows = sorted(_energy_rows(readings, p, "all"), key=lambda r: (r["k_series"],
                                                                    r["background"]))
    paper = [r for r in rows if r["background"] in PAPER_BACKGROUNDS]
    if not paper:
        return None
    cells = "; ".join("%s K, K_0 %s: %s (floor %s)" % (
        r["k_series"], r["background"], "from %g L0" % r["threshold_amplitude"]
        if _finite(r.get("threshold_amplitude")) else "never above it",
        "%.2g" % r["noise_floor"] if _finite(r.get("noise_floor")) else "none") for r in rows)
    above = [r for r in paper if _finite(r.get("threshold_amplitude"))
             and r["threshold_amplitude"] > bound]
    if above:
        lead = ("Measured cause: the reading of E. Today's E subtracts the control's K step by "
                "step; with the paper's background K_0 (the reference's) the threshold lies above "
                "%g L0 in %d of %d readings" % (bound, len(above), len(paper)))
    else:
        lead = ("%s by any reading of E: with the paper's background K_0, as with today's, no "
                "threshold lies above %g L0" % (NOT_REPRODUCED, bound))
    return "%s. The threshold of the median E over the times, over W, per reading: %s." % (
        lead, cells)


def exponent_cause(basis, readings):
    p = basis["pressure"]
    fits = [r for r in _energy_rows(readings, p, "above_floor", ("W", "W+extension"))
            if _finite(r.get("b")) and _finite(r.get("b_err"))]
    if not fits:
        return None
    passing = [r for r in fits if exponent_agrees(r["b"], r["b_err"])]
    if passing:
        paper = [r for r in passing if r["background"] in PAPER_BACKGROUNDS]
        return ("Measured cause: the reading of E. Over the events above their twins' floor, %d "
                "of the %d readings give b within the statement's rule (|b − 2| ≤ max(3 se, 0.2))"
                "%s: %s." % (len(passing), len(fits), ", %d of them with the paper's background "
                             "K_0 (the reference's)" % len(paper) if paper else "",
                             "; ".join(_fit(r) for r in passing)))
    lo, hi = min(fits, key=lambda r: r["b"]), max(fits, key=lambda r: r["b"])
    sigmas = [abs(2.0 - r["b"]) / r["b_err"] for r in fits if r["b_err"] > 0]
    text = ["%s by any of the %d readings of E fitted over the events above their twins' floor "
            "(K total or bulk; K_0 the control's, the reference's steady background or the one "
            "before W; over W or W and the extension): b from %s to %s%s." % (
                NOT_REPRODUCED, len(fits), _fit(lo), _fit(hi),
                ", %s standard errors %s 2" % (_span(sigmas, "%.0f"), "below" if hi["b"] < 2
                                                 else "from") if sigmas else "")]
    every = [r["b"] for r in _energy_rows(readings, p, "all", ("W", "W+extension"))
             if _finite(r.get("b"))]
    if every:
        text.append("Over all events (the small E near the floor included) b spans %s."
                    % _span(every, "%.2f"))
    return " ".join(text)


def _fit(r):
    return "%.2f ± %.2f (n = %d; %s K, K_0 %s, %s)" % (r["b"], r["b_err"], r["n"], r["k_series"],
                                                       r["background"], r["span"])


# --- R_s -----------------------------------------------------------------------------------------

def rs_cause(basis, readings):
    rows = [r for r in readings["rs"] if _same(r.get("pressure_mpa"), basis["pressure"])]
    groups = sorted({r["contact_group"] for r in rows})
    judged = {}
    for g in groups:
        rg = [r for r in rows if r["contact_group"] == g and _finite(r.get("median_excess"))]
        floor = rg[0].get("noise_floor") if rg else None
        if rg and _finite(floor):
            judged[g] = ({r["amplitude"]: r["median_excess"] for r in rg}, floor)
    if not judged:
        return None
    passing = [g for g, (med, floor) in judged.items() if rs_agrees(med, floor)]
    if passing:
        return "Measured cause: counted per interaction group, %s reproduces it." % (
            ", ".join(g.replace("_", "–") for g in passing))
    text = ["%s by any interaction group." % NOT_REPRODUCED]
    for g, (med, floor) in judged.items():
        large = [m for a, m in med.items() if a >= 6e-6]
        above = sorted(a for a, m in med.items() if m > floor)
        text.append("%s (floor %.2g): %s; above its floor at %s." % (
            g.replace("_", "–"), floor, "median peak excess at A ≥ 6e-6 up to %.2g, %.1f× the "
            "floor" % (max(large), max(large) / floor) if large and floor > 0 else
            "no amplitude ≥ 6e-6", "A = " + ", ".join("%g" % a for a in above) if above
            else "no amplitude"))
    hidden = all(max([m for a, m in med.items() if a >= 6e-6] or [0.0]) <= 10 * floor
                 for med, floor in judged.values())
    if hidden and "all" in judged and len(judged) > 1:
        text.append("No group rises to 10× its own floor at A ≥ 6e-6: separating the groups "
                    "brings out no profound change that the mixed count hides.")
    return " ".join(text)


# --- the clock advance ---------------------------------------------------------------------------

def clock_cause(basis):
    floor, medians = basis.get("floor"), basis.get("medians") or []
    if not _finite(floor) or not medians:
        return None
    large = [(a, m) for a, m in medians if a >= 6e-6]
    small = [(a, m) for a, m in medians if a < 6e-6]
    within = [a for a, m in large if not m > floor]
    loud = [a for a, m in small if abs(m) > floor]
    text = [NOT_REPRODUCED + "."]
    if within:
        text.append("At A = %s the median advance stays within the twins' floor of %.2g t0: the "
                    "twins, one gouge particle moved by 1e-12 L0 at the fork and nothing else, "
                    "move the next large slip as much." % (", ".join("%g" % a for a in within),
                                                           floor))
    if loud:
        text.append("At A = %s, below the paper's 6e-6, the advance already exceeds the floor."
                    % ", ".join("%g" % a for a in loud))
    if not large:
        text.append("No clock-advance run at A ≥ 6e-6 has a next slip to time.")
    return " ".join(text)


# --- all -----------------------------------------------------------------------------------------

def causes(items, readings, regime_cells=None, velocity=0.004, regime_choices=None):
    """{topic: cause} for every statement whose verdict is "differs". `regime_choices`: the rows
    of the regime map's choices.csv, if it has one."""
    out = {}
    for s in items:
        if s["verdict"] != "differs":
            continue
        basis = s.get("basis") or {}
        kind = basis.get("kind")
        text = None
        if kind == "mu_level":
            text = mu_cause(basis, readings, velocity)
        elif kind == "regime":
            text = regime_cause(basis, velocity, regime_cells, regime_choices)
        elif kind == "energy_threshold":
            text = threshold_cause(basis, readings)
        elif kind == "exponent":
            text = exponent_cause(basis, readings)
        elif kind == "rs":
            text = rs_cause(basis, readings)
        elif kind == "clock_advance":
            text = clock_cause(basis)
        if text is None and kind in ("mu_level", "energy_threshold", "exponent", "rs"):
            text = ("Not traced: the campaign has no readings of this measure (a database from "
                    "before them, or none filled: `campaign query DIR mu-readings`).")
        out[s["topic"]] = text or NOT_TRACED + "."
    return out
