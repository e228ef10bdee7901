"""Errors of a study: each names what was wrong and where it came from."""


class SweepError(Exception):
    """A problem that stops a study before or while it runs (bad study file, archive,
    output folder); the message says what and where."""


class StudyError(SweepError):
    """A study file that cannot be run: names the file, the line and the key."""

    def __init__(self, path, line, key, message):
        self.path, self.line, self.key = path, line, key
        where = f"{path}:{line}" if line else f"{path}"
        super().__init__(f"{where}: {key}: {message}" if key else f"{where}: {message}")


class CaseFailure(Exception):
    """One case that failed (FMU error, non-finite output, timeout, rig run error): it
    becomes a row with status 'failed' and this message; the other cases go on."""
