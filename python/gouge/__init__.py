"""gouge: a campaign folder of the gouge DEM solver as pandas tables, a run file through h5py.

    import gouge
    c = gouge.Campaign("runs/quick")
    c.runs(); c.measures(); c.fork_points()           # the database's tables
    c.friction_drops(); c.thresholds(); c.clock_advance()   # computed by `campaign query`
    r = c.reference(40); r.series(); r.state()

The reference: docs/reference/python.md. Every reading of a campaign folder from Python goes
through this package.
"""
from gouge.errors import BadInput, RunFileError
from gouge.units import MPA_TO_MODEL
from gouge.binary import campaign_binary, query
from gouge.run_file import Run, SERIES, GROUPS
from gouge.folder import Campaign


def run_file(path):
    """A Run for a lone run file (written by `dem`): series(), state(), scene(), open()."""
    return Run.from_file(path)


__all__ = ["BadInput", "RunFileError", "MPA_TO_MODEL", "campaign_binary", "query", "Run",
           "SERIES", "GROUPS", "Campaign", "run_file"]
