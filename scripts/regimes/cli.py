"""The exit convention of the regimes scripts: bad input is one line and exit 2, a failed run
one line and exit 1, as the solver's own commands do."""
import sys


class BadInput(Exception):
    pass


def guarded(prog, body):
    """body()'s exit code; a BadInput or RuntimeError it raises becomes one line on stderr."""
    try:
        return body()
    except BadInput as e:
        sys.stderr.write("%s: %s\n" % (prog, e))
        return 2
    except RuntimeError as e:
        sys.stderr.write("%s: %s\n" % (prog, e))
        return 1
