"""The regime map of a study of references only (docs/regime-map/README.md): each (sigma_n, V)
cell's class on log axes, borderline cells ringed, with the paper's two points (Ferdowsi et al.
2013: 4 MPa steady sliding, 40 MPa stick-slip, both at V = 0.004 L0/t0) drawn in their classes.
The classes are the C++ measure's (orchestrator/measure/regime_class.hpp), read from the regimes
table; this module only draws them and writes the cells as CSV beside the figure.
"""
import csv
import io

CLASSES = {  # class: marker, colour
    "stick-slip": ("o", "tab:red"),
    "steady sliding": ("s", "tab:blue"),
    "transitional": ("^", "tab:orange"),
}
PAPER_POINTS = [  # pressure (MPa), V (L0/t0), the paper's class
    (4.0, 0.004, "steady sliding"),
    (40.0, 0.004, "stick-slip"),
]
CSV_COLUMNS = ["source", "pressure_mpa", "velocity", "drive_distance", "slips", "slip_rate",
               "slip_rate_se", "k_jump", "k_jump_log_se", "mu_p5", "mu_p50", "mu_p95",
               "mu_spread_se", "sigma_p5_mpa", "sigma_p95_mpa", "class", "borderline",
               "borderline_rules"]


def table_csv(cells):
    """The cells and the paper's points as CSV text (source: this study, or paper)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for g in cells:
        w.writerow(dict(g, source="this study"))
    for p, v, cls in PAPER_POINTS:
        w.writerow({"source": "paper", "pressure_mpa": p, "velocity": v, "class": cls})
    return buf.getvalue()


def draw(cells, plt, ring_label="borderline (%d): repeat with 3 packings"):
    """The figure of the map (matplotlib's pyplot given), and its caption. `ring_label` names
    the ringed cells (with their count)."""
    fig, ax = plt.subplots(figsize=(8.0, 4.8))
    for cls, (marker, colour) in CLASSES.items():
        sel = [g for g in cells if g["class"] == cls]
        ax.scatter([g["velocity"] for g in sel], [g["pressure_mpa"] for g in sel], s=90,
                   marker=marker, color=colour, label="%s (%d)" % (cls, len(sel)), zorder=3)
    ring = [g for g in cells if g.get("borderline")]
    if ring:
        ax.scatter([g["velocity"] for g in ring], [g["pressure_mpa"] for g in ring], s=260,
                   facecolors="none", edgecolors="black", linewidths=1.2, zorder=4,
                   label=ring_label % len(ring))
    for p, v, cls in PAPER_POINTS:
        marker, colour = CLASSES[cls]
        ax.scatter([v * 1.18], [p], s=140, marker="*", color=colour, edgecolors="black",
                   linewidths=0.8, zorder=5)
        ax.annotate("paper: %s" % cls, (v * 1.18, p), textcoords="offset points", xytext=(8, 4),
                    fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.margins(0.15)
    ax.set_xlabel("shear speed V (L0/t0)")
    ax.set_ylabel("normal stress σn (MPa)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7)  # beside the cells, never over one
    fig.tight_layout()
    distances = sorted({round(g["drive_distance"], 12) for g in cells})
    caption = ("Regime map — %d cells (σn × V), each a reference sheared over %s L0 of drive, "
               "classified over the second half of it by the rules of docs/regime-map/README.md "
               "(slip rate, median K jump over the bulk background, μ's p5–p95 spread); ringed: "
               "borderline (a value within 2 standard errors of a threshold). Stars, beside "
               "V = 0.004: the paper's two points in the paper's classes (4 MPa steady sliding, "
               "40 MPa stick-slip). The cells: regime_map.csv."
               % (len(cells), " / ".join("%g" % d for d in distances)))
    return fig, caption
