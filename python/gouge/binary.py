"""The `campaign` program, which computes every derived table (thresholds, friction drops, ...):
Python asks it rather than repeating its rules.

Where it is looked for, first found wins:
  1. $GOUGE_CAMPAIGN;
  2. <prefix>/bin/campaign of the prefix this package is installed under
     (<prefix>/lib/python3.X/dist-packages/gouge);
  3. build/bin/campaign of the source tree this package sits in (<tree>/python/gouge);
  4. `campaign` on PATH.
"""
import json
import os
import shutil
import subprocess

from gouge.errors import BadInput

_HERE = os.path.dirname(os.path.abspath(__file__))


def _candidates():
    env = os.environ.get("GOUGE_CAMPAIGN")
    if env:
        return [env], True
    prefix = os.path.normpath(os.path.join(_HERE, "..", "..", "..", ".."))
    tree = os.path.normpath(os.path.join(_HERE, "..", ".."))
    found = [os.path.join(prefix, "bin", "campaign"), os.path.join(tree, "build", "bin", "campaign")]
    on_path = shutil.which("campaign")
    return found + ([on_path] if on_path else []), False


def campaign_binary():
    """The path of the `campaign` program; BadInput if there is none."""
    paths, from_env = _candidates()
    for p in paths:
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    if from_env:
        raise BadInput("GOUGE_CAMPAIGN=%s: not an executable `campaign` program" % paths[0])
    raise BadInput("no `campaign` program found (looked at %s and PATH); set GOUGE_CAMPAIGN"
                   % ", ".join(paths[:2]))


def query(folder, table, pressure=None):
    """The rows of `campaign query FOLDER TABLE --format json` as a list of dicts (JSON null as
    None); BadInput with the program's last error line if it fails."""
    argv = [campaign_binary(), "query", folder, table, "--format", "json"]
    if pressure is not None:
        argv += ["--pressure", repr(float(pressure))]
    r = subprocess.run(argv, capture_output=True, text=True)
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["exit code %d" % r.returncode])[-1]
        raise BadInput("campaign query %s %s: %s" % (folder, table, last))
    try:
        rows = json.loads(r.stdout) if r.stdout.strip() else []
    except ValueError as e:
        raise BadInput("campaign query %s %s: not JSON (%s)" % (folder, table, e))
    if not isinstance(rows, list):
        raise BadInput("campaign query %s %s: expected a JSON array of rows" % (folder, table))
    return rows
