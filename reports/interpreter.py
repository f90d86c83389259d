"""numpy, h5py and matplotlib come from Debian packages; a `python3` earlier on PATH (pyenv) may
not see them. ensure(name) re-runs the script under the system interpreter in that case (import
this module before numpy)."""

import os
import sys

DEBIAN_PYTHON = "/usr/bin/python3"


def ensure(script):
    try:
        import numpy  # noqa: F401
        import h5py  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as e:
        if (os.path.exists(DEBIAN_PYTHON) and not os.environ.get("GOUGE_REPORT_REEXEC")
                and os.path.realpath(sys.executable) != os.path.realpath(DEBIAN_PYTHON)):
            os.environ["GOUGE_REPORT_REEXEC"] = "1"
            os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON] + sys.argv)
        sys.stderr.write("%s: %s (needs python3-numpy, python3-h5py, python3-matplotlib)\n"
                         % (script, e))
        sys.exit(1)
