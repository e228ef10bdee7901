"""Rig cases: the study's scenario file with the case's overrides, run by the
``hydromuscle-testbed`` binary (``run --jobs 1 --no-plots -q``) on the worker against
the archive the worker was sent; the run folder's ``summary.json`` comes back as the
case's summary and its ``timeseries.csv`` gives the metrics.

From the summary (computed by the testbed on every step of the measured window):
``efficiency``, ``positive_work_j``, ``supply_energy_j`` and ``rms_error_deg``. From the
time series (one row every ``output_every`` steps): shifts (level changes between rows),
peak unit pressure, upshift lag and settle time, as :mod:`hydromuscle_sweep.metrics`
defines them.

A cluster node needs the binary (``cargo build --release -p hydromuscle-testbed``), found
as ``HYDROMUSCLE_TESTBED`` or the study's ``testbed`` on its ``PATH``.
"""

import csv
import json
import math
import os
import shutil
import subprocess
import tempfile

import numpy as np

from . import metrics
from .errors import CaseFailure


def testbed_binary(name):
    """The testbed binary on this machine: ``HYDROMUSCLE_TESTBED``, else `name` (a path,
    or looked up on PATH)."""
    env = os.environ.get("HYDROMUSCLE_TESTBED")
    if env:
        if not os.access(env, os.X_OK):
            raise CaseFailure(f"HYDROMUSCLE_TESTBED = {env} is not an executable file on this worker")
        return env
    if os.sep in name:
        if not os.access(name, os.X_OK):
            raise CaseFailure(f"testbed binary {name} is not an executable file on this worker")
        return name
    found = shutil.which(name)
    if found is None:
        raise CaseFailure(f"no {name!r} on this worker's PATH (build it with cargo build --release -p hydromuscle-testbed, or set HYDROMUSCLE_TESTBED)")
    return found


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise CaseFailure(f"value {v} cannot be written to a scenario file")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    raise CaseFailure(f"value {v!r} cannot be written to a scenario file")


def scenario_text(scenario, overrides, values, archive, name):
    """The scenario file of one case: `scenario` (parsed) with top-level `overrides`,
    the driver's archive at `archive` and its parameters updated by `values`."""
    top = {k: v for k, v in scenario.items() if k != "driver"}
    top.update(overrides)
    top["name"] = name
    drv = dict(scenario["driver"])
    params = dict(drv.pop("parameters", {}))
    params.update(values)
    drv["archive"] = archive
    lines = [f"{k} = {_toml_value(v)}" for k, v in top.items()]
    lines.append("\n[driver]")
    lines += [f"{k} = {_toml_value(v)}" for k, v in drv.items()]
    lines.append("\n[driver.parameters]")
    lines += [f"{json.dumps(k)} = {_toml_value(v)}" for k, v in params.items()]
    return "\n".join(lines) + "\n"


def _read_series(path):
    """The columns of a run's ``timeseries.csv`` by the names its header gives them (the
    testbed's ``run/timeseries.rs`` defines them: ``time_s``, ``angle_deg``, the driver's
    channels such as ``recruitment_level``, ``reference_deg``, ``unit<k>_pressure_Pa``,
    and ``fiber<k>_slack`` per fiber)."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r)
        rows = np.array([[float(x) for x in row] for row in r])
    return {h: rows[:, i] for i, h in enumerate(head)}


def _column(ts, name):
    """Column `name` of a time series, or a case failure naming it and the header."""
    if name not in ts:
        raise CaseFailure(f"timeseries.csv has no column {name!r} (its header: {', '.join(ts)})")
    return ts[name]


def _numbered(ts, prefix, suffix):
    """The columns ``<prefix><k><suffix>``, k = 1, 2, ... as long as the header has them."""
    out = []
    while f"{prefix}{len(out) + 1}{suffix}" in ts:
        out.append(ts[f"{prefix}{len(out) + 1}{suffix}"])
    return out


def run_rig_case(ext, case, settings):
    """Runs one rig case; returns (metrics, summary JSON text)."""
    binary = testbed_binary(settings["testbed"])
    sc = settings["scenario"]
    overrides = dict(case["scenario"])
    for k, study_k in (("duration", "stop_time"), ("dt", "step"), ("measure_from", "measure_from")):
        overrides.setdefault(k, settings[study_k])
    name = f"case-{case['key']}"
    with tempfile.TemporaryDirectory(prefix="hydromuscle-rig-") as work:
        path = os.path.join(work, "scenario.toml")
        with open(path, "w") as f:
            f.write(scenario_text(sc, overrides, case["values"], ext.fmu_path, name))
        cmd = [binary, "run", path, "--out", work, "--jobs", "1", "--no-plots", "-q"]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=settings["timeout"])
        except subprocess.TimeoutExpired:
            raise CaseFailure(f"timeout: the rig run exceeded {settings['timeout']} s of wall time") from None
        if p.returncode != 0:
            tail = (p.stderr or p.stdout).strip().splitlines()[-3:]
            raise CaseFailure(f"hydromuscle-testbed exited with {p.returncode}: {' | '.join(tail)}")
        folder = os.path.join(work, name)
        with open(os.path.join(folder, "summary.json")) as f:
            summary_text = f.read()
        summary = json.loads(summary_text)
        ts = _read_series(os.path.join(folder, "timeseries.csv"))
    t = _column(ts, "time_s")
    level = _column(ts, "recruitment_level").astype(np.int64)
    unit_pressures = _numbered(ts, "unit", "_pressure_Pa")
    fiber_slack = _numbered(ts, "fiber", "_slack")
    vals = {**sc["driver"].get("parameters", {}), **case["values"]}
    fpu = int(vals.get("bundle.fibers_per_unit", 2))
    if int(vals.get("recruitment.mode", 1)) == 0:  # the SEM: every fiber on one valve
        fpu *= int(vals.get("bundle.units", 3))
    pressures = np.column_stack(unit_pressures) if unit_pressures else np.zeros((len(t), 0))
    slack = np.column_stack([s > 0.5 for s in fiber_slack]) if fiber_slack else None
    ref = metrics.Reference(
        mode=int(vals.get("reference.mode", 1)),
        frequency=float(vals.get("reference.sine.frequency", 0.25)),
        amplitude=float(vals.get("reference.sine.amplitude", 0.0)),
        startup_ramp=float(vals.get("reference.startup_ramp", 4.0)),
    )
    tr = metrics.Trace(t=t, reference=np.radians(_column(ts, "reference_deg")), angle=np.radians(_column(ts, "angle_deg")), level=level, pressures=pressures, slack=slack, fibers_per_unit=fpu)
    for key in ("positive_work", "fluid_energy"):
        if summary.get(key) is None:
            why = summary.get("not_measured", {}).get(key, "not reported")
            raise CaseFailure(f"the rig run measured no {key}: {why}")
    out = metrics.compute(tr, ref, overrides["measure_from"], overrides["duration"], summary["positive_work"], summary["fluid_energy"], set(settings["metrics"]))
    # the summary's own figures where it has them (summary.json rounds each to its meaning)
    if "efficiency" in out and summary.get("efficiency") is not None:
        out["efficiency"] = float(summary["efficiency"])
    if "rms_error_deg" in out:
        out["rms_error_deg"] = float(summary["rms_tracking_error_deg"])
    return out, summary_text
