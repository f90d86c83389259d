"""The package's errors: one line each, naming the file and what was expected."""


class BadInput(Exception):
    """Not a campaign folder, an unreadable database, a `campaign query` that failed, or no
    `campaign` program to ask (a report's exit code 2)."""


class RunFileError(BadInput):
    """A run's HDF5 file is missing, does not open or lacks what was asked for."""
