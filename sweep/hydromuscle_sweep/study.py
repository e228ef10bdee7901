"""The study file (TOML): what to run, read and checked before anything is submitted.

```toml
[study]
name = "recruitment_tradeoff"     # required
description = "..."
kind = "fmu"                      # "fmu" (fmpy, default) or "rig" (hydromuscle-testbed)
archive = "../build/fmu/HydraulicMuscleBundle-fmi2.fmu"  # relative to this file
scenario = "../scenarios/ch2_lift_4.54kg_vr.toml"        # rig only
stop_time = 28.0                  # s (rig: the scenario's duration unless given)
step = 0.001                      # s (fmu: the archive's default step unless given)
measure_from = 8.0                # s, start of the measured window
metrics = ["efficiency", "rms_error_deg"]   # default: all of metrics.METRIC_COLUMNS
timeout = 600.0                   # s of wall time per case
batch_size = 0                    # cases per task, 0: chosen from the case count

[fixed]                           # start values of every case
"controller.gain_source" = 1

[[group]]                         # the cases are the union of the groups
name = "vr"
design = "grid"                   # grid, list, latin_hypercube, random (design.py)
samples = 20                      # latin_hypercube / random
seed = 1
[group.fixed]                     # start values of this group's cases
[group.parameters]
"recruitment.upshift_fraction" = { from = 0.70, to = 0.98, count = 8 }
"arm.load_mass" = [0.0, 2.27, 4.54]
"bundle.units, bundle.fibers_per_unit" = [[2, 3], [3, 2]]   # varied together
```

Names are the archive's variables (parameters and inputs; rig studies also take
``scenario.<key>`` for the scenario file's top-level numbers). Every value is checked
against the variable's type and declared min/max; every case is then initialised once
in the FMU on the client (:mod:`hydromuscle_sweep.precheck`), so combinations the model
refuses (e.g. more fibers than it has) are refused with the FMU's own message before
anything is submitted. Errors name the file, the line and the key.
"""

import hashlib
import json
import math
import os
import re
import tomllib

from . import design as design_mod
from .archive import Archive
from .errors import StudyError, SweepError
from .metrics import METRIC_COLUMNS
from .toml_lines import KeyLines

# The project root (the source tree the package lives in): a scenario's relative paths
# are looked up relative to the scenario file's folder, then relative to it, as the
# testbed does (testbed/src/scenario/paths.rs).
PROJECT_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def scenario_path(path, scenario_dir):
    """The file a scenario's `path` names: as written when absolute, else the first of
    `scenario_dir/path` and `PROJECT_ROOT/path` that exists (the first when none does,
    so the archive's own error names it)."""
    if os.path.isabs(path):
        return path
    tried = [os.path.join(scenario_dir, path), os.path.join(PROJECT_ROOT, path)]
    return next((t for t in tried if os.path.exists(t)), tried[0])

STUDY_KEYS = {"name", "description", "kind", "archive", "scenario", "stop_time", "step", "measure_from", "metrics", "timeout", "batch_size", "testbed"}
GROUP_KEYS = {"name", "design", "samples", "seed", "fixed", "parameters"}
TOP_KEYS = {"study", "fixed", "group"}
#: Scenario keys a rig study may vary (``scenario.<key>``) and their types.
SCENARIO_KEYS = {"duration": float, "dt": float, "load_mass": float, "initial_angle_deg": float, "output_every": int, "measure_from": float}


class Case:
    """One run: its position, group, the FMU start values, the scenario overrides (rig),
    and the hash that keys it in the result table."""

    def __init__(self, index, group, values, scenario, key):
        self.index, self.group, self.values, self.scenario, self.key = index, group, values, scenario, key

    def __repr__(self):
        return f"Case({self.index}, {self.group!r}, {self.values})"


class Group:
    """One `[[group]]`: a design over parameter axes, with its own fixed values."""

    def __init__(self, name, design, axes, samples, seed, fixed):
        self.name, self.design, self.axes, self.samples, self.seed, self.fixed = name, design, axes, samples, seed, fixed


class Study:
    """A study file read and checked (see module docs)."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        self.dir = os.path.dirname(self.path)
        try:
            with open(self.path, "rb") as f:
                raw = f.read()
        except OSError as e:
            raise SweepError(f"study {path}: cannot be read: {e.strerror}") from None
        self.text = raw.decode("utf-8", "replace")
        try:
            doc = tomllib.loads(self.text)
        except tomllib.TOMLDecodeError as e:
            m = re.search(r"line (\d+)", str(e))
            line = getattr(e, "lineno", None) or (int(m.group(1)) if m else 0)
            raise StudyError(path, line, None, f"not valid TOML: {e}") from None
        self.lines = KeyLines(self.text)
        self._read(doc)

    # --- errors -------------------------------------------------------------------

    def error(self, path, message, key=None):
        """A :class:`StudyError` at the line of `path` (tuple of table names and keys)."""
        key = key if key is not None else ".".join(str(p[0] if isinstance(p, tuple) else p) for p in path)
        return StudyError(self.path, self.lines.line(*path), key, message)

    def _unknown(self, table, allowed, path):
        for k in table:
            if k not in allowed:
                raise self.error(path + (k,), f"unknown key (allowed: {', '.join(sorted(allowed))})")

    # --- reading ------------------------------------------------------------------

    def _read(self, doc):
        self._unknown(doc, TOP_KEYS, ())
        st = doc.get("study")
        if not isinstance(st, dict):
            raise StudyError(self.path, 0, "study", "missing table [study]")
        self._unknown(st, STUDY_KEYS, ("study",))
        p = ("study",)
        self.name = self._str(st, "name", p, required=True)
        self.description = self._str(st, "description", p) or ""
        self.kind = self._str(st, "kind", p) or "fmu"
        if self.kind not in ("fmu", "rig"):
            raise self.error(p + ("kind",), f"{self.kind!r}: must be \"fmu\" or \"rig\"")
        self.scenario_path = None
        self.scenario = None
        if self.kind == "rig":
            self._read_scenario(st)
        elif "scenario" in st:
            raise self.error(p + ("scenario",), "only a rig study (kind = \"rig\") runs a scenario")
        archive = self._str(st, "archive", p)
        if archive is None and self.kind == "rig":
            archive = self.scenario_archive
        elif archive is not None:
            archive = os.path.join(self.dir, archive)
        if archive is None:
            raise self.error(p, "missing key `archive` (the FMU archive, relative to the study file)", key="study.archive")
        try:
            self.archive = Archive(archive)
        except SweepError as e:
            raise self.error(p + ("archive",), str(e)) from None
        sc = self.scenario or {}
        self.stop_time = self._num(st, "stop_time", p, default=sc.get("duration", self.archive.default_stop))
        self.step = self._num(st, "step", p, default=sc.get("dt", self.archive.default_step or 1e-3))
        self.measure_from = self._num(st, "measure_from", p, default=sc.get("measure_from", 0.0), minimum=0.0)
        if self.stop_time is None or self.stop_time <= 0:
            raise self.error(p + ("stop_time",), f"{self.stop_time}: must be a positive time in s")
        if self.step <= 0 or self.step > self.stop_time:
            raise self.error(p + ("step",), f"{self.step}: must be in (0, stop_time = {self.stop_time}] s")
        n = self.stop_time / self.step
        if abs(n - round(n)) > 1e-6:
            raise self.error(p + ("step",), f"stop_time {self.stop_time} s is not a whole number of steps of {self.step} s")
        if self.measure_from >= self.stop_time:
            raise self.error(p + ("measure_from",), f"{self.measure_from} s: must be before stop_time = {self.stop_time} s")
        metrics = st.get("metrics", list(METRIC_COLUMNS))
        if not isinstance(metrics, list) or not metrics:
            raise self.error(p + ("metrics",), "must be a non-empty list of metric names")
        for m in metrics:
            if m not in METRIC_COLUMNS:
                raise self.error(p + ("metrics",), f"unknown metric {m!r} (known: {', '.join(METRIC_COLUMNS)})")
        self.metrics = list(dict.fromkeys(metrics))
        self.timeout = self._num(st, "timeout", p, default=600.0, minimum=1e-3)
        self.batch_size = int(self._num(st, "batch_size", p, default=0, minimum=0, integer=True))
        self.testbed = self._str(st, "testbed", p) or "hydromuscle-testbed"
        fixed = doc.get("fixed", {})
        if not isinstance(fixed, dict):
            raise self.error(("fixed",), "must be a table of start values")
        self.fixed = {k: self._value(("fixed", k), k, v) for k, v in fixed.items()}
        groups = doc.get("group")
        if groups is None:
            groups = [{"name": "all", "design": "list"}]
        if not isinstance(groups, list):
            raise self.error(("group",), "must be an array of tables [[group]]")
        self.groups = [self._group(i, g) for i, g in enumerate(groups)]
        names = [g.name for g in self.groups]
        for i, n_ in enumerate(names):
            if names.index(n_) != i:
                raise self.error((("group", i), "name"), f"{n_!r}: a group of this name is already defined")
        self.cases = self._expand()

    def _read_scenario(self, st):
        p = ("study",)
        rel = self._str(st, "scenario", p, required=True)
        self.scenario_path = os.path.join(self.dir, rel)
        try:
            with open(self.scenario_path, "rb") as f:
                text = f.read().decode("utf-8", "replace")
            self.scenario = tomllib.loads(text)
        except OSError as e:
            raise self.error(p + ("scenario",), f"{rel}: cannot be read: {e.strerror}") from None
        except tomllib.TOMLDecodeError as e:
            raise self.error(p + ("scenario",), f"{rel}: not valid TOML: {e}") from None
        self.scenario_text = text
        drv = self.scenario.get("driver", {})
        if drv.get("kind") != "fmu" or "archive" not in drv:
            raise self.error(p + ("scenario",), f"{rel}: its [driver] is not an FMU archive (kind = \"fmu\", archive = ...)")
        self.scenario_archive = scenario_path(drv["archive"], os.path.dirname(self.scenario_path))
        self.scenario_fmi_version = int(drv.get("fmi_version", 3))

    def _str(self, t, k, p, required=False):
        if k not in t:
            if required:
                raise self.error(p, f"missing key `{k}`", key=".".join(p + (k,)))
            return None
        if not isinstance(t[k], str):
            raise self.error(p + (k,), f"{t[k]!r}: must be a string")
        return t[k]

    def _num(self, t, k, p, default=None, minimum=None, integer=False):
        if k not in t:
            return default
        v = t[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
            raise self.error(p + (k,), f"{v!r}: must be {'an integer' if integer else 'a number'}")
        if minimum is not None and v < minimum:
            raise self.error(p + (k,), f"{v}: must be at least {minimum}")
        return float(v) if not integer else v

    def _value(self, path, name, v):
        """`v` checked as a start value of `name` (type and declared range)."""
        if name.startswith("scenario."):
            key = name[len("scenario.") :]
            if self.kind != "rig":
                raise self.error(path, f"{name}: scenario keys exist in rig studies only")
            if key not in SCENARIO_KEYS:
                raise self.error(path, f"unknown scenario key {key!r} (known: {', '.join(SCENARIO_KEYS)})")
            typ = SCENARIO_KEYS[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or (typ is int and not isinstance(v, int)):
                raise self.error(path, f"{v!r}: {name} must be {'an integer' if typ is int else 'a number'}")
            if v <= 0 and key not in ("initial_angle_deg", "measure_from", "load_mass"):
                raise self.error(path, f"{v}: {name} must be positive")
            return typ(v)
        var = self.archive.settable(name)
        if var is None:
            why = "is not a parameter or input" if name in self.archive.variables else "is not a variable"
            close = self.archive.close_names(name)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise self.error(path, f"{name} {why} of {self.archive.file_name}{hint}")
        if var.kind == "boolean":
            if not isinstance(v, bool):
                raise self.error(path, f"{v!r}: {name} is Boolean (true / false)")
            return v
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.error(path, f"{v!r}: {name} must be a number")
        if var.kind == "integer":
            if not isinstance(v, int) and not float(v).is_integer():
                raise self.error(path, f"{v}: {name} is an integer variable")
            v = int(v)
        elif var.kind == "real":
            v = float(v)
        else:
            raise self.error(path, f"{name} has a type the sweep does not set")
        if v != v or v in (float("inf"), float("-inf")):
            raise self.error(path, f"{v}: {name} must be finite")
        if var.min is not None and v < var.min:
            raise self.error(path, f"{v} is below {name}'s min = {var.min:g} ({self.archive.file_name}'s modelDescription)")
        if var.max is not None and v > var.max:
            raise self.error(path, f"{v} is above {name}'s max = {var.max:g} ({self.archive.file_name}'s modelDescription)")
        return v

    def _group(self, i, g):
        p = (("group", i),)
        if not isinstance(g, dict):
            raise self.error(p, "must be a table")
        self._unknown(g, GROUP_KEYS, p)
        name = self._str(g, "name", p) or f"group{i + 1}"
        dsg = self._str(g, "design", p) or "grid"
        if dsg not in design_mod.DESIGNS:
            raise self.error(p + ("design",), f"{dsg!r}: must be one of {', '.join(design_mod.DESIGNS)}")
        samples = seed = None
        if dsg in ("latin_hypercube", "random"):
            if "samples" not in g:
                raise self.error(p, f"design {dsg!r} needs `samples`", key=f"group[{i}].samples")
            samples = int(self._num(g, "samples", p, minimum=1, integer=True))
            seed = int(self._num(g, "seed", p, default=0, integer=True))
        else:
            for k in ("samples", "seed"):
                if k in g:
                    raise self.error(p + (k,), f"only latin_hypercube and random designs take `{k}`")
        fixed = g.get("fixed", {})
        if not isinstance(fixed, dict):
            raise self.error(p + ("fixed",), "must be a table of start values")
        fixed = {k: self._value(p + ("fixed", k), k, v) for k, v in fixed.items()}
        params = g.get("parameters", {})
        if not isinstance(params, dict):
            raise self.error(p + ("parameters",), "must be a table")
        axes = [self._axis(p + ("parameters", k), k, v, dsg) for k, v in params.items()]
        seen = {}
        for a in axes:
            for n in a.names:
                if n in seen or n in fixed:
                    raise self.error(p + ("parameters",), f"{n} is set twice in group {name!r}")
                seen[n] = True
        if dsg == "list" and axes and len({len(a) for a in axes}) > 1:
            raise self.error(p + ("parameters",), f"design 'list' zips its parameters: lengths {[len(a) for a in axes]} differ")
        return Group(name, dsg, axes, samples, seed, fixed)

    def _axis(self, path, key, spec, dsg):
        names = tuple(n.strip() for n in key.split(","))
        if isinstance(spec, list):
            if not spec:
                raise self.error(path, "an empty list of values")
            if len(names) > 1:
                vals = []
                for row in spec:
                    if not isinstance(row, list) or len(row) != len(names):
                        raise self.error(path, f"{row!r}: each entry must list {len(names)} values ({', '.join(names)})")
                    vals.append(tuple(self._value(path, n, x) for n, x in zip(names, row)))
            else:
                vals = [(self._value(path, names[0], x),) for x in spec]
            return design_mod.Axis(names, values=vals)
        if isinstance(spec, dict):
            if len(names) > 1:
                raise self.error(path, "variables varied together take a list of value tuples")
            n = names[0]
            var = self.archive.settable(n)
            integer = var is not None and var.kind == "integer" or (n.startswith("scenario.") and SCENARIO_KEYS.get(n[9:]) is int)
            if dsg == "grid" or dsg == "list":
                allowed = {"from", "to", "count"}
                bad = set(spec) - allowed
                if bad or not allowed <= set(spec):
                    raise self.error(path, f"a {dsg} range is {{ from = .., to = .., count = .. }}, got {sorted(spec)}")
                lo, hi, cnt = spec["from"], spec["to"], spec["count"]
                if not isinstance(cnt, int) or isinstance(cnt, bool) or cnt < 1:
                    raise self.error(path, f"count = {cnt!r}: must be a positive integer")
            else:
                allowed = {"min", "max"}
                if set(spec) != allowed:
                    raise self.error(path, f"a {dsg} range is {{ min = .., max = .. }}, got {sorted(spec)}")
                lo, hi, cnt = spec["min"], spec["max"], None
            lo, hi = self._value(path, n, lo), self._value(path, n, hi)
            if hi < lo:
                raise self.error(path, f"range {lo} .. {hi} is empty")
            return design_mod.Axis(names, lo=lo, hi=hi, count=cnt, integer=integer)
        if dsg == "list":
            return design_mod.Axis(names, values=[(self._value(path, names[0], spec),)])
        raise self.error(path, f"{spec!r}: a parameter takes a list of values or a range table")

    # --- cases --------------------------------------------------------------------

    def _expand(self):
        cases, by_key = [], {}
        for gi, g in enumerate(self.groups):
            for j, params in enumerate(design_mod.expand(g.design, g.axes, g.samples, g.seed)):
                for n, v in params.items():  # ranges were checked at their ends
                    params[n] = self._value((("group", gi), "parameters"), n, v)
                allv = {**self.fixed, **g.fixed, **params}
                values = {k: v for k, v in allv.items() if not k.startswith("scenario.")}
                scen = {k[9:]: v for k, v in allv.items() if k.startswith("scenario.")}
                key = self.case_key(values, scen)
                if key in by_key:
                    other = by_key[key]
                    raise self.error((("group", gi), "parameters"), f"case {j + 1} of group {g.name!r} repeats case {other.index} of group {other.group!r} ({params})")
                c = Case(len(cases), g.name, values, scen, key)
                by_key[key] = c
                cases.append(c)
        return cases

    def case_key(self, values, scenario):
        """Hash of a case: the archive's instantiation token, the start values, the
        scenario overrides (rig: and the scenario file), stop time, step, window."""
        doc = {
            "kind": self.kind,
            "token": self.archive.token,
            "values": sorted(values.items()),
            "scenario": sorted(scenario.items()),
            "stop_time": self.stop_time,
            "step": self.step,
            "measure_from": self.measure_from,
            "metrics": sorted(self.metrics),
        }
        if self.kind == "rig":
            doc["scenario_file"] = hashlib.sha256(self.scenario_text.encode()).hexdigest()
        return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:24]

    def parameter_columns(self):
        """Every name any group sets or varies (beyond [fixed]), in study order: the
        result table's parameter columns."""
        out = {}
        for g in self.groups:
            for n in g.fixed:
                out[n] = True
            for a in g.axes:
                for n in a.names:
                    out[n] = True
        return list(out)

    def effective(self, case, name):
        """The value `name` takes in `case` (its start value in the archive where the
        study does not set it)."""
        if name.startswith("scenario."):
            k = name[9:]
            return case.scenario.get(k, (self.scenario or {}).get(k))
        if name in case.values:
            return case.values[name]
        if self.kind == "rig":
            scenario = {**(self.scenario or {}), **case.scenario}
            # the scenario's load and start pose set the archive's arm.load_mass and
            # arm.initial_angle (rad), as the testbed does
            if name == "arm.load_mass" and "load_mass" in scenario:
                return scenario["load_mass"]
            if name == "arm.initial_angle" and "initial_angle_deg" in scenario:
                return math.radians(scenario["initial_angle_deg"])
            v = scenario.get("driver", {}).get("parameters", {}).get(name)
            if v is not None:
                return v
        return self.archive.variables[name].start
