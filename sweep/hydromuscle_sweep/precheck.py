"""Every case initialised once in the FMU on the client before anything is submitted:
the model's own validation (``ExitInitializationMode``: e.g. more fibers than the FMU
has, a cascade without its gains) refuses impossible combinations with a message naming
the parameter, so a study never starts with cases that cannot run."""

import shutil
import tempfile
import time

from .errors import CaseFailure, StudyError
from .fmu_case import FmuSession, spec_of
from .worker import _safe_extract

#: Refused cases listed in the error (the total is given too).
_LIST = 5


def check(study, cases=None):
    """Initialises each case of `study` (or `cases`); raises :class:`StudyError` listing
    the refused ones. Returns the seconds it took."""
    cases = study.cases if cases is None else cases
    t0 = time.perf_counter()
    work = tempfile.mkdtemp(prefix="hydromuscle-sweep-check-")
    base = {}
    if study.kind == "rig":
        base = dict(study.scenario["driver"].get("parameters", {}))
    try:
        _safe_extract(study.archive.path, work)
        s = FmuSession(work, spec_of(study.archive), instance_name="precheck")
        refused = []
        try:
            for c in cases:
                try:
                    s.initialise({**base, **c.values}, study.stop_time)
                except CaseFailure as e:
                    refused.append((c, str(e)))
                    s.close()
                    s = FmuSession(work, spec_of(study.archive), instance_name="precheck")
        finally:
            s.close()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if refused:
        c0 = refused[0][0]
        gi = [g.name for g in study.groups].index(c0.group)
        lines = [f"case {c.index} (group {c.group!r}: {_short(study, c)}): {msg}" for c, msg in refused[:_LIST]]
        more = f"\n  ... and {len(refused) - _LIST} more" if len(refused) > _LIST else ""
        raise StudyError(
            study.path,
            study.lines.line(("group", gi), "parameters"),
            f"group[{gi}]",
            f"{len(refused)} of {len(cases)} cases are refused by the FMU at initialisation (nothing was submitted):\n  " + "\n  ".join(lines) + more,
        )
    return time.perf_counter() - t0


def _short(study, case):
    names = study.parameter_columns()
    return ", ".join(f"{n} = {study.effective(case, n)}" for n in names)
