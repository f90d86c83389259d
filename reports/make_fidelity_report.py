#!/usr/bin/env python3
"""The fidelity chart of several campaign folders of one study: each cheaper model's
error in the drop table against its cost, the seed spread drawn as a band.

Usage: make_fidelity_report.py FULL MODEL... --seeds S1 S2 [S3...] [--out OUTDIR]
                               [--campaign EXE]

FULL is the full model's folder, each MODEL a cheaper model's, each S the full model's study with
another packing seed (at least two: they give the spread). `campaign report` calls this when it
is given more than one folder. Writes OUTDIR (default FULL/report/fidelity): ladder.json (costs,
errors and every compare row), ladder.md (the table) and fig_error_vs_cost.png/.svg; the error is
defined in reports/fidelity.py. Exit 0 success, 1 a failed comparison, 2 bad input.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import fidelity  # noqa: E402


class BadInput(Exception):
    pass


def named(folders):
    """(name, folder) pairs; a name is the folder's own name, made unique by its position."""
    names, out = set(), []
    for k, f in enumerate(folders):
        name = os.path.basename(os.path.normpath(f)) or f
        if name in names:
            name = "%s (%d)" % (name, k + 1)
        names.add(name)
        out.append((name, f))
    return out


def build(a):
    for f in [a.full] + a.models + a.seeds:
        if not os.path.isfile(os.path.join(f, "campaign.db")):
            raise BadInput("%s: not a campaign folder (no campaign.db)" % f)
    if len(a.seeds) < 2:
        raise BadInput("--seeds: needs at least two folders of the full model's study with other "
                       "seeds (they give the spread a difference must leave), got %d"
                       % len(a.seeds))
    every = named([a.full] + a.seeds + a.models)
    kinds = ["full"] + ["seed"] * len(a.seeds) + ["rung"] * len(a.models)
    points = []
    for (name, folder), kind in zip(every, kinds):
        print("[fidelity] %s (%s): comparing" % (name, kind), flush=True)
        points.append(fidelity.point(a.campaign, name, kind, folder, a.full, a.seeds))
    out = a.out or os.path.join(a.full, "report", "fidelity")
    table = fidelity.write(points, out, os.path.abspath(a.full))
    sys.stdout.write(table)
    print("[fidelity] wrote %s/ladder.md, ladder.json, fig_error_vs_cost.png" % out)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("full", help="the full model's campaign folder")
    ap.add_argument("models", nargs="*", help="cheaper models' campaign folders")
    ap.add_argument("--seeds", nargs="+", default=[], metavar="DIR",
                    help="the full model's study with other seeds (at least two)")
    ap.add_argument("--out", help="output folder (default FULL/report/fidelity)")
    ap.add_argument("--campaign", default=os.path.join(os.path.dirname(HERE), "build", "bin",
                                                       "campaign"))
    a = ap.parse_args(argv)
    try:
        if not os.access(a.campaign, os.X_OK):
            raise BadInput("%s: no campaign executable (build first: bash scripts/build)"
                           % a.campaign)
        return build(a)
    except BadInput as e:
        sys.stderr.write("make_fidelity_report.py: %s\n" % e)
        return 2
    except (RuntimeError, OSError) as e:
        sys.stderr.write("make_fidelity_report.py: %s\n" % e)
        return 1


if __name__ == "__main__":
    sys.exit(main())
