"""The readings beside a campaign's measures as Markdown tables for the paper study's page: μ read
four ways, R_s per interaction group, the exponent b per reading of E. The rows are those of
`campaign query DIR mu-readings | rs-groups | energy-exponents --format json`
(docs/reference/database.md, "Readings (schema 5)").
"""

from reports.make_report import finite

# The amplitudes (L0) the R_s table shows, where the campaign has them: both sides of the paper's
# statement (no change up to 1e-6, a profound one from 6e-6). Without any of them, every amplitude.
RS_SHOWN = (1e-7, 1e-6, 6e-6, 1e-5, 2e-5, 4e-5)


def _cell(v, form="%.3g"):
    return form % v if finite(v) else "—"


def _pressure_key(r):
    return -1.0 if r.get("pressure_mpa") is None else r["pressure_mpa"]


def readings_section(readings):
    """Markdown lines of the three tables (an empty table's rows are left out)."""
    lines = ["## The readings beside the measures", "",
             "Definitions: [database.md](../reference/database.md#readings-schema-5). No reading "
             "replaces a measure; a reading of μ is *offered* only if the paper's definition "
             "supports it and it stays in 0.1–0.3.", ""]
    if readings["mu"]:
        lines += mu_table(readings["mu"]) + [""]
    if readings["rs"]:
        lines += ["R_s: the median over the vibration times of the peak excess over the "
                  "control, at these amplitudes (L0); `*` above the group's twins' floor.", ""]
        lines += rs_table(readings["rs"]) + [""]
    if readings["energy"]:
        lines += ["The exponent b of E ∝ Δτ^b over the events above their twins' floor, and "
                  "the threshold of E per reading (γ̇ over the blocks' thickness; over the "
                  "gouge's, every E is multiplied by one factor):", ""]
        lines += energy_table(readings["energy"]) + [""]
    return lines


def mu_table(rows):
    lines = ["| MPa | V | phase | reading | mean | p5–p95 | in 0.1–0.3 | supported | offered |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in sorted(rows, key=lambda r: (r["pressure_mpa"], r.get("velocity") or 0.0,
                                         r["phase"] != "steady", r["reading"])):
        share = 100 * r["in_range"] if isinstance(r.get("in_range"), (int, float)) else None
        lines.append("| %g | %s | %s | %s | %s | %s–%s | %s %% | %s | %s |" % (
            r["pressure_mpa"], _cell(r.get("velocity"), "%g"), r["phase"], r["reading"],
            _cell(r.get("mean")), _cell(r.get("p5")), _cell(r.get("p95")), _cell(share, "%.1f"),
            "yes" if r.get("supported") else "no",
            "–" if r.get("offered") is None else ("yes" if r["offered"] else "no")))
    return lines


def rs_table(rows):
    present = sorted({r["amplitude"] for r in rows})
    shown = [a for a in present if any(abs(a - s) <= 1e-9 * s for s in RS_SHOWN)] or present
    lines = ["| MPa | group | floor | " + " | ".join("%g" % a for a in shown) + " |",
             "| --- | --- | --- | " + " | ".join("---" for _ in shown) + " |"]
    for p, g in sorted({(r["pressure_mpa"], r["contact_group"]) for r in rows}):
        by = {r["amplitude"]: r for r in rows if r["pressure_mpa"] == p
              and r["contact_group"] == g}
        floor = next(iter(by.values())).get("noise_floor")
        cells = ["—" if a not in by else _cell(by[a].get("median_excess"), "%.2g") +
                 ("*" if by[a].get("above_floor") else "") for a in shown]
        lines.append("| %g | %s | %s | %s |" % (p, g, _cell(floor, "%.2g"), " | ".join(cells)))
    return lines


def energy_table(rows):
    lines = ["| K | K_0 | span | MPa | b ± se (n) | E threshold (L0) |",
             "| --- | --- | --- | --- | --- | --- |"]
    chosen = [r for r in rows if r.get("selection") == "above_floor"
              and r.get("thickness") == "blocks"]
    for r in sorted(chosen, key=lambda r: (r["k_series"], r["background"], r["span"],
                                           _pressure_key(r))):
        lines.append("| %s | %s | %s | %s | %s ± %s (%d) | %s |" % (
            r["k_series"], r["background"], r["span"],
            "all" if r.get("pressure_mpa") is None else "%g" % r["pressure_mpa"],
            _cell(r.get("b"), "%.2f"), _cell(r.get("b_err"), "%.2f"), r.get("n") or 0,
            "—" if r.get("pressure_mpa") is None else
            _cell(r.get("threshold_amplitude"), "%g")))
    return lines
