"""An FMU archive as a study sees it: its bytes (shipped to the workers), its identity
(FMI version, model identifier, instantiation token) and its variables with their
causality, variability, type, start value and declared min/max (read with fmpy from the
archive's own modelDescription.xml)."""

import hashlib
import os
from dataclasses import dataclass

from fmpy import read_model_description

from .errors import SweepError

_REAL = {"Real", "Float64", "Float32"}
_INTEGER = {"Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Enumeration"}


@dataclass(frozen=True)
class Variable:
    """One variable of the modelDescription."""

    name: str
    value_reference: int
    kind: str  # "real", "integer", "boolean" or "other"
    causality: str
    variability: str
    start: object
    min: float | None
    max: float | None
    description: str


def _number(x):
    if x is None:
        return None
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def _start(kind, s):
    if s is None:
        return None
    try:
        if kind == "real":
            return float(s)
        if kind == "integer":
            return int(s)
        if kind == "boolean":
            return s if isinstance(s, bool) else str(s).lower() in ("true", "1")
    except (TypeError, ValueError):
        return None
    return s


class Archive:
    """An FMU archive read from `path` (the study's `archive`)."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        try:
            with open(self.path, "rb") as f:
                self.data = f.read()
        except OSError as e:
            raise SweepError(f"archive {path}: cannot be read: {e.strerror}") from None
        try:
            md = read_model_description(self.path, validate=False)
        except Exception as e:  # fmpy raises plain Exceptions for broken archives
            raise SweepError(f"archive {path}: not an FMU archive fmpy can read: {e}") from None
        if md.coSimulation is None:
            raise SweepError(f"archive {path}: has no co-simulation interface")
        self.fmi_version = md.fmiVersion
        self.major = int(md.fmiVersion.split(".")[0])
        if self.major not in (2, 3):
            raise SweepError(f"archive {path}: FMI {md.fmiVersion}; the sweep runs FMI 2.0 and 3.0")
        self.model_identifier = md.coSimulation.modelIdentifier
        # fmpy keeps the FMI 3 instantiationToken in `guid` too
        self.token = md.guid
        self.model_name = md.modelName
        self.sha256 = hashlib.sha256(self.data).hexdigest()
        exp = md.defaultExperiment
        self.default_stop = _number(exp.stopTime) if exp is not None else None
        self.default_step = _number(exp.stepSize) if exp is not None else None
        self.variables = {}
        for v in md.modelVariables:
            kind = "real" if v.type in _REAL else "integer" if v.type in _INTEGER else "boolean" if v.type == "Boolean" else "other"
            self.variables[v.name] = Variable(
                name=v.name,
                value_reference=v.valueReference,
                kind=kind,
                causality=v.causality,
                variability=v.variability,
                start=_start(kind, v.start),
                min=_number(v.min),
                max=_number(v.max),
                description=v.description or "",
            )

    @property
    def file_name(self):
        """The archive's file name (what a worker writes it as)."""
        return os.path.basename(self.path)

    def settable(self, name):
        """The variable `name` if a study may give it a start value (a parameter or an
        input that is not constant); None if the archive has no such variable."""
        v = self.variables.get(name)
        if v is None or v.causality not in ("parameter", "input") or v.variability == "constant":
            return None
        return v

    def close_names(self, name, n=3):
        """Up to `n` variable names close to `name` (for 'did you mean')."""
        import difflib

        return difflib.get_close_matches(name, list(self.variables), n=n, cutoff=0.6)
