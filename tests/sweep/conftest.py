"""Shared pieces of the design-study tests: the FMI 2 archive scripts/build-fmu.sh built,
small study files (short stop times, so the suite stays cheap), the CLI as a process."""
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU2 = ROOT / "build" / "fmu" / "HydraulicMuscleBundle-fmi2.fmu"
SWEEP = [sys.executable, "-m", "hydromuscle_sweep.cli"]


@pytest.fixture(scope="session")
def fmu2():
    if not FMU2.is_file():
        pytest.fail(f"{FMU2} is missing: run scripts/build-fmu.sh first")
    return FMU2


LIFT_FIXED = """
[fixed]
"controller.gain_source" = 1
"controller.gain_set" = 1
"reference.startup_ramp" = 0.5
"""


def study_file(tmp_path, body, name="t", stop=2.0, measure_from=1.0, extra="", fixed=LIFT_FIXED):
    """Writes a study file around `body` (its [[group]] tables) and returns its path."""
    p = tmp_path / f"{name}.toml"
    p.write_text(
        f"""[study]
name = "{name}"
archive = "{FMU2}"
stop_time = {stop}
step = 0.001
measure_from = {measure_from}
{extra}
{fixed}
{body}
"""
    )
    return p


def grid(loads, ups):
    """A VR group over loads x upshift fractions."""
    return f"""
[[group]]
name = "vr"
[group.parameters]
"arm.load_mass" = {list(loads)}
"recruitment.upshift_fraction" = {list(ups)}
"""


def sweep(*args, check=True, env=None, **kw):
    """Runs the CLI; returns the CompletedProcess."""
    p = subprocess.run(SWEEP + [str(a) for a in args], capture_output=True, text=True, env=env, cwd=ROOT, **kw)
    if check and p.returncode != 0:
        raise AssertionError(f"hydromuscle-sweep {' '.join(map(str, args))} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p


def wait_for(pred, timeout, what):
    """Polls `pred` every 50 ms until it holds; fails the test after `timeout` s."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if pred():
            return
        time.sleep(0.05)
    pytest.fail(f"timed out after {timeout} s waiting for {what}")


def parts(out):
    """Finished batch files in a study folder."""
    d = Path(out) / "parts"
    return list(d.glob("part-*.parquet")) if d.is_dir() else []


def stop_process(p, timeout=10):
    """Ends a process this test started (by its handle: SIGTERM, then SIGKILL)."""
    if p.poll() is None:
        p.terminate()
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout)


def env_with_path():
    e = dict(os.environ)
    e["PYTHONUNBUFFERED"] = "1"
    return e
