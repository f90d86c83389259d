#!/usr/bin/env python3
"""Run the fidelity ladder and chart each model's error against its cost.

Every campaign file in the ladder folder (campaigns/fidelity) names the full model as its
`base` and changes one thing; `seed*.json` change only the packing's seed and give the natural
spread. Each campaign runs in RUNS/<name> (a cut run resumes where it stopped; a finished one is
not run again). Then, for every model, `campaign compare FULL MODEL --seeds SEEDS... --format
json`, and into OUT: ladder.json (costs, errors, the compare rows), ladder.md (the table) and
fig_error_vs_cost.png/.svg. reports/fidelity.py defines the error.

A rung whose campaign fails is listed and left out; the others go on. Exit 0 when every campaign
ran and was compared, 1 when one failed (or the full model did), 2 on bad input.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "reports"))
sys.path.insert(0, os.path.join(ROOT, "scripts", "regimes"))
import fidelity  # noqa: E402
from cli import BadInput, guarded  # noqa: E402

class Ladder:
    def __init__(self, a):
        self.a = a
        self.models = self.read_models()

    def read_models(self):
        """[(name, file, kind)] with the full model first, then the seeds, then the rungs."""
        files = sorted(glob.glob(os.path.join(self.a.ladder, "*.json")))
        if not files:
            raise BadInput("%s: no campaign files" % self.a.ladder)
        full, seeds, rungs = None, [], []
        for f in files:
            try:
                doc = json.load(open(f))
            except (OSError, ValueError) as e:
                raise BadInput("%s: %s" % (f, e))
            if not isinstance(doc, dict) or not isinstance(doc.get("base"), str):
                raise BadInput("%s: /base: missing (a ladder rung names the full model)" % f)
            base = os.path.abspath(os.path.join(os.path.dirname(f), doc["base"]))
            if full is None:
                full = base
            elif base != full:
                raise BadInput("%s: /base = %s: every rung must name the same full model (%s)"
                               % (f, doc["base"], full))
            name = doc.get("name") or os.path.splitext(os.path.basename(f))[0]
            kind = "seed" if os.path.basename(f).startswith("seed") else "rung"
            (seeds if kind == "seed" else rungs).append((name, f, kind))
        for f in self.a.extra or []:
            doc = json.load(open(f)) if os.path.isfile(f) else None
            if not isinstance(doc, dict) or not isinstance(doc.get("base"), str) or \
                    os.path.abspath(os.path.join(os.path.dirname(f), doc["base"])) != full:
                raise BadInput("--extra %s: must be a campaign file whose base is %s" % (f, full))
            rungs.append((doc.get("name") or os.path.splitext(os.path.basename(f))[0], f, "rung"))
        if not os.path.exists(full):
            raise BadInput("%s: no such full model (the rungs' base)" % full)
        if self.a.only:
            known = {n for n, _, _ in seeds + rungs}
            unknown = sorted(set(self.a.only) - known)
            if unknown:
                raise BadInput("--only %s: not in %s (%s)" % (" ".join(unknown), self.a.ladder,
                                                              " ".join(sorted(known))))
            rungs = [m for m in rungs if m[0] in self.a.only]
        full_name = json.load(open(full)).get("name", "full")
        return [(full_name, full, "full")] + seeds + rungs

    def workdir(self, name):
        return os.path.join(self.a.runs, name)

    def run(self, k, name, file):
        """Runs (or resumes) one campaign; its wall time if it ran uninterrupted from nothing."""
        done = os.path.join(self.workdir(name), "ladder_done.json")
        if os.path.exists(done):
            return json.load(open(done))
        fresh = not os.path.exists(os.path.join(self.workdir(name), "campaign.db"))
        log = self.workdir(name) + ".log"
        os.makedirs(self.a.runs, exist_ok=True)
        print("[ladder] %d/%d %s: running (log %s)" % (k + 1, len(self.models), name, log),
              flush=True)
        t0 = time.time()
        cmd = [self.a.campaign, "run", file, "--workdir", self.workdir(name)]
        if self.a.jobs:
            cmd += ["--jobs", str(self.a.jobs)]
        with open(log, "a") as out:
            rc = subprocess.call(cmd, stdout=out, stderr=subprocess.STDOUT)
        if rc == 2:
            raise BadInput("%s: refused by campaign run (last lines of %s)" % (file, log))
        if rc != 0:
            raise RuntimeError("%s: campaign run exit %d (see %s)" % (file, rc, log))
        record = {"wall_seconds": time.time() - t0 if fresh else None}
        with open(done + ".tmp", "w") as f:
            json.dump(record, f)
        os.replace(done + ".tmp", done)
        print("[ladder] %d/%d %s: done in %.0f s" % (k + 1, len(self.models), name,
                                                   time.time() - t0), flush=True)
        return record

    def build(self):
        """The table; the models that failed to run are left out of it and listed."""
        records, self.failures = {}, []
        for k, (name, file, kind) in enumerate(self.models):
            if not self.a.no_run:
                try:
                    records[name] = self.run(k, name, file)
                except RuntimeError as e:
                    if kind == "full":
                        raise
                    print("[ladder] %s" % e, flush=True)
                    self.failures.append(str(e))
            elif not os.path.exists(os.path.join(self.workdir(name), "campaign.db")):
                raise BadInput("%s: not run (drop --no-run)" % self.workdir(name))
            else:
                done = os.path.join(self.workdir(name), "ladder_done.json")
                records[name] = json.load(open(done)) if os.path.exists(done) else {}
        ran = [(n, kind) for n, _, kind in self.models if n in records]
        seeds = [self.workdir(n) for n, kind in ran if kind == "seed"]
        if len(seeds) < 2:
            raise BadInput("%s: needs at least two seed*.json that ran, for the spread"
                           % self.a.ladder)
        points = []
        for n, kind in ran:
            p = fidelity.point(self.a.campaign, n, kind, self.workdir(n),
                               self.workdir(self.models[0][0]), seeds)
            p["wall_seconds"] = records[n].get("wall_seconds")
            points.append(p)
        return fidelity.write(points, self.a.out, self.models[0][1], self.failures)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ladder", default=os.path.join(ROOT, "campaigns", "fidelity"),
                    help="folder of the ladder's campaign files")
    ap.add_argument("--runs", default=os.path.join(ROOT, "runs", "fidelity"),
                    help="where the campaigns run (one folder each)")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "fidelity", "report"),
                    help="where the table, numbers and chart go")
    ap.add_argument("--only", nargs="+", metavar="NAME", help="these rungs only (and the seeds)")
    ap.add_argument("--extra", nargs="+", metavar="FILE",
                    help="more models with the same base, e.g. campaigns/fast.json")
    ap.add_argument("--no-run", action="store_true", help="only compare what has run")
    ap.add_argument("--jobs", type=int, help="campaign run --jobs (default: the campaign's)")
    ap.add_argument("--campaign", default=os.path.join(ROOT, "build", "bin", "campaign"))
    a = ap.parse_args(argv)
    if a.jobs is not None and a.jobs < 1:
        ap.error("--jobs must be positive")

    def body():
        if not os.access(a.campaign, os.X_OK):
            raise BadInput("%s: no campaign executable (build first: bash scripts/build)"
                           % a.campaign)
        ladder = Ladder(a)
        sys.stdout.write(ladder.build())
        return 1 if ladder.failures else 0
    return guarded("ladder.py", body)


if __name__ == "__main__":
    sys.exit(main())
