"""What each statement of the paper that a campaign does not reproduce comes from: the evidence of
the campaign's own readings (`campaign query DIR mu-readings | rs-groups | energy-exponents`,
docs/reference/database.md) and, for the regimes, of a regime map's cells (its regime_map.csv).

`causes(items, readings, regime_cells)` gives {topic: text} for the statements whose verdict is
"differs". A text starts with its finding: "Not reproduced with the paper's constants" where every
reading the paper's words admit still differs, or the measured cause where one was found. The
numbers come from the campaign and the map given; the cross-code and choice measurements it
points to are pages of this repository (docs/regimes.md).
"""

import math

PAPER_MU = (0.1, 0.3)
PAPER_B = 2.0
NOT_REPRODUCED = "Not reproduced with the paper's constants"
# The readings of mu the paper's definition admits (`supported` of mu-readings).
MU_LABEL = {"driver": "the driver's own", "mean_normal": "over the mean of both blocks'",
            "substrate": "the substrate's", "sum_normal": "over the sum of both blocks'"}
# The defensible readings of E (docs/notes/readings.md): the paper's background K_0.
PAPER_BACKGROUNDS = ("steady", "before")


def _finite(v):
    return isinstance(v, (int, float)) and math.isfinite(v)


def _rows(table, **match):
    return [r for r in table if all(_same(r.get(k), v) for k, v in match.items())]


def _same(a, b):
    if isinstance(b, float) and _finite(a):
        return abs(a - b) <= 1e-9 * max(1.0, abs(b))
    return a == b


def _pressure(topic):
    """The pressure (MPa) a statement's topic names ('… at 40 MPa'), None for all pressures."""
    words = topic.replace("(", " ").replace(")", " ").split()
    for k, w in enumerate(words[:-1]):
        if words[k + 1] == "MPa":
            try:
                return float(w)
            except ValueError:
                return None
    return None


# --- mu ------------------------------------------------------------------------------------------

def mu_cause(p, readings):
    steady = _rows(readings["mu"], pressure_mpa=p, phase="steady")
    if not steady:
        return None
    supported = [r for r in steady if r.get("supported")]
    inside = [r for r in supported if r.get("offered")]
    if inside:
        return ("A reading the paper's definition admits lands in %.1f–%.1f: %s." % (
            PAPER_MU + (", ".join(_mu_cell(r) for r in inside),)))
    text = ["%s. Every reading of μ the paper's definition (\"the shear stress of the granular "
            "layer divided by its confining stress\") admits lies above %.1f in steady state: %s."
            % (NOT_REPRODUCED, PAPER_MU[1], "; ".join(_mu_cell(r) for r in supported))]
    for r in steady:
        if r["reading"] == "sum_normal" and _finite(r.get("p5")):
            text.append("Only τ %s normal stresses, half of the mean's by arithmetic, lands at "
                        "p5–p95 %.3f–%.3f, and the definition divides by one confining stress."
                        % (MU_LABEL["sum_normal"], r["p5"], r["p95"]))
    for r in _rows(readings["mu"], pressure_mpa=p, phase="loading", reading="driver"):
        if _finite(r.get("in_range")):
            text.append("The loading phase before the peak (%.3g–%.3g t0) crosses the range on "
                        "its rise: %.0f %% of its samples lie in it." % (
                            r["t_begin"], r["t_end"], 100 * r["in_range"]))
    text.append("ESyS-Particle, given the same constants, shears the same layer at μ 0.47 "
                "([regimes.md §8](../regimes.md#8-cross-check-against-esys-particle-the-papers-code)), "
                "and none of the choices the paper leaves open (damping, ESyS-Particle's "
                "conventions, gouge thickness, roughness, preparation) brings μ below 0.39 "
                "([§10](../regimes.md#10-the-table-of-choices-at-paper-size-measured)).")
    return " ".join(text)


def _mu_cell(r):
    return "%s %.3f (p5–p95 %.3f–%.3f)" % (MU_LABEL.get(r["reading"], r["reading"]), r["mean"],
                                          r["p5"], r["p95"])


# --- the regime at 4 MPa -------------------------------------------------------------------------

def regime_cause(p, velocity, cells):
    """The regime statement at p against the regime map's cells: the map's own points of the
    paper (source "paper") say what the paper has, the study's cells what the layer does."""
    study = [c for c in cells or [] if c.get("source", "this study") != "paper"]
    paper = {c["pressure_mpa"]: c["class"] for c in cells or [] if c.get("source") == "paper"}
    here = [c for c in study if _same(c["pressure_mpa"], p) and _same(c["velocity"], velocity)]
    if not here:
        return ("No cell of a regime map at %g MPa and V = %g was given (`--regime-map`): the "
                "map places the regime (docs/regime-map)." % (p, velocity))
    c = here[0]
    cell = ("On the regime map (reduced scene) the layer at %g MPa and V = %g is %s: %d slips "
            "over D = %g L0, bursts of K %.0f× the bulk background%s." % (
                p, velocity, c["class"], c["slips"], c["drive_distance"], c["k_jump"],
                " (borderline)" if c.get("borderline") else ""))
    if paper.get(p) == c["class"]:
        return ("The map's cell is %s, as the paper says; this campaign's reference at paper size "
                "is not (another scene or drive distance than the map's). %s" % (c["class"], cell))
    steady = [x for x in study if x["class"] == "steady sliding"]
    stick = sorted({x["pressure_mpa"] for x in study if x["class"] == "stick-slip"})
    speeds = sorted({x["velocity"] for x in study})
    return " ".join([
        NOT_REPRODUCED + ".", cell,
        "%s of the map's %d cells (σn %g–%g MPa, V %g–%g) slides steadily%s." % (
            "None" if not steady else "%d" % len(steady), len(study),
            min(x["pressure_mpa"] for x in study), max(x["pressure_mpa"] for x in study),
            speeds[0], speeds[-1],
            "" if not stick else "; stick-slip needs σn ≥ %g MPa" % stick[0]),
        "The paper's two pressures differ in this layer too, but from stick-slip to "
        "transitional slips, not to steady sliding; the map's slower rows (V < %g) would place "
        "steady sliding if it exists ([the map](../regime-map/README.md))." % speeds[0]])


def read_regime_cells(path):
    """The cells of a regime_map.csv (`campaign report` of a regime-map study) as dicts."""
    import csv
    out = []
    with open(path, newline="", encoding="utf-8") as f:
        for r in csv.DictReader(f):
            cell = dict(r)
            for k in ("pressure_mpa", "velocity", "drive_distance", "k_jump"):
                cell[k] = float(r[k]) if r.get(k) not in (None, "") else float("nan")
            cell["slips"] = int(float(r["slips"])) if r.get("slips") else 0
            cell["borderline"] = r.get("borderline") in ("1", "true", "True")
            out.append(cell)
    return out


# --- E: its threshold and its exponent -----------------------------------------------------------

def _energy_rows(readings, p, selection="all", span="W"):
    return [r for r in readings["energy"] if _same(r.get("pressure_mpa"), p)
            and r.get("selection") == selection and r.get("span") == span
            and r.get("thickness") == "blocks"]


def threshold_cause(p, bound, readings):
    rows = _energy_rows(readings, p)
    if not rows:
        return None
    cells = []
    for r in sorted(rows, key=lambda r: (r["k_series"], r["background"])):
        a = r.get("threshold_amplitude")
        cells.append("%s K, K_0 %s: %s (floor %.2g)" % (
            r["k_series"], r["background"], "from %g" % a if _finite(a) else "none",
            r["noise_floor"] if _finite(r.get("noise_floor")) else float("nan")))
    paper = [r for r in rows if r["background"] in PAPER_BACKGROUNDS]
    agree = [r for r in paper if not _finite(r.get("threshold_amplitude"))
             or r["threshold_amplitude"] > bound]
    if agree:
        lead = ("The reading of E: today's E subtracts the control's K step by step, the paper's "
                "the reference's background K_0. With the paper's K_0 the threshold lies above "
                "%g L0 in %d of its %d readings" % (bound, len(agree), len(paper)))
    else:
        lead = ("%s by any reading of E: with the paper's background K_0 as with today's, E "
                "rises above its twins' floor at or below %g L0" % (NOT_REPRODUCED, bound))
    return "%s. Threshold of the median E over the times, over W: %s." % (lead, "; ".join(cells))


def exponent_cause(p, readings):
    above = _energy_rows(readings, p, selection="above_floor") + \
        _energy_rows(readings, p, selection="above_floor", span="W+extension")
    fits = [r for r in above if _finite(r.get("b")) and _finite(r.get("b_err"))]
    if not fits:
        return None
    lo, hi = min(fits, key=lambda r: r["b"]), max(fits, key=lambda r: r["b"])
    sigmas = [(PAPER_B - r["b"]) / r["b_err"] for r in fits if r["b_err"] > 0]
    return ("%s by any reading of E. Over the events above their twins' floor, every choice of "
            "K (total, bulk), K_0 (the control, the reference's steady background, the "
            "background before W) and span (W, W and the extension) gives b = %.2f ± %.2f "
            "(n = %d) to %.2f ± %.2f (n = %d), %.0f–%.0f standard errors below 2; over all "
            "events b moves with the choice, pulled by the small E near the floor." % (
                NOT_REPRODUCED, lo["b"], lo["b_err"], lo["n"], hi["b"], hi["b_err"], hi["n"],
                min(sigmas), max(sigmas)))


# --- R_s -----------------------------------------------------------------------------------------

def rs_cause(p, readings):
    rows = _rows(readings["rs"], pressure_mpa=p)
    if not rows:
        return None
    text = ["%s by any interaction group." % NOT_REPRODUCED]
    for group in sorted({r["contact_group"] for r in rows}):
        g = [r for r in rows if r["contact_group"] == group and _finite(r.get("median_excess"))]
        if not g:
            continue
        floor = g[0].get("noise_floor")
        large = [r for r in g if r["amplitude"] >= 6e-6]
        if not large:
            continue
        above = [r["amplitude"] for r in g if r.get("above_floor")]
        text.append("%s: median peak excess %.2g–%.2g at A ≥ 6e-6 against a twins' floor of "
                    "%.2g (%s)." % (
                        group.replace("_", "–"), min(r["median_excess"] for r in large),
                        max(r["median_excess"] for r in large), floor,
                        "above it from A = %g" % min(above) if above else "never above it"))
    floors = {r["contact_group"]: r["noise_floor"] for r in rows if _finite(r.get("noise_floor"))}
    if "all" in floors and len(floors) > 1:
        others = [v for g, v in floors.items() if g != "all"]
        text.append("A profound change would be 10× the floor. Each group's floor (%.2g–%.2g) is "
                    "at least the mixed count's (%.2g): fewer contacts make a noisier ratio, so "
                    "separating the groups brings out no rise the mixed count hides."
                    % (min(others), max(others), floors["all"]) if min(others) >= floors["all"]
                    else "A profound change would be 10× the floor.")
    return " ".join(text)


# --- all -----------------------------------------------------------------------------------------

def causes(items, readings, regime_cells=None, velocity=0.004):
    """{topic: cause} for every statement whose verdict is "differs"."""
    out = {}
    for s in items:
        if s["verdict"] != "differs":
            continue
        topic, p = s["topic"], _pressure(s["topic"])
        text = None
        if topic.startswith("μ level"):
            text = mu_cause(p, readings)
        elif topic.startswith("regime at"):
            text = regime_cause(p, velocity, regime_cells)
        elif topic.startswith("threshold at"):
            text = threshold_cause(p, 1e-6 if p == 40 else 5e-7, readings)
        elif topic.startswith("E ∝"):
            text = exponent_cause(p, readings)
        elif topic.startswith("R_s at"):
            text = rs_cause(p, readings)
        elif topic.startswith("clock advance"):
            text = clock_cause(s)
        out[topic] = text or ("No reading of this campaign bears on it%s." % (
            "" if any(readings.values()) else " (its readings tables are empty: a database "
            "from before them, or `campaign query DIR mu-readings` has not filled them)"))
    return out


def clock_cause(statement):
    return ("%s above the chaos floor: the twins, each one gouge particle moved by 1e-12 L0 at "
            "the fork and nothing else, move the next large slip about as much as the vibration "
            "does (%s)." % (NOT_REPRODUCED, statement["ours"]))
