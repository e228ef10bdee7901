"""Rig cases: the chapter 2 lift scenario with the case's overrides, run by the
hydromuscle-testbed binary (--jobs 1) on the workers against the archive they were sent;
the summary comes back with the row and the metrics match the summary's."""
import json
import os
from pathlib import Path

import pytest

from conftest import ROOT, sweep
from hydromuscle_sweep import results

BIN = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "hydromuscle-testbed"


def test_rig_study_runs_the_scenario_with_overrides(tmp_path, fmu2):
    if not BIN.is_file():
        pytest.fail(f"{BIN} is missing: cargo build --release -p hydromuscle-testbed")
    p = tmp_path / "rig.toml"
    p.write_text(
        f"""[study]
name = "rig"
kind = "rig"
scenario = "{ROOT / 'scenarios' / 'ch2_lift_4.54kg_vr.toml'}"
archive = "{ROOT / 'build' / 'fmu' / 'HydraulicMuscleBundle-fmi3.fmu'}"
stop_time = 6.0
measure_from = 4.0
[[group]]
name = "up"
[group.parameters]
"recruitment.upshift_fraction" = [0.8, 0.95]
"scenario.output_every" = [1]
"""
    )
    out = tmp_path / "out"
    env = dict(os.environ, HYDROMUSCLE_TESTBED=str(BIN))
    sweep("run", p, "--out", out, "--workers", "2", "-q", env=env)
    rows = results.read(str(out)).to_pylist()
    assert len(rows) == 2 and all(r["status"] == "ok" for r in rows), [r["error"] for r in rows]
    for r in rows:
        s = json.loads(r["rig_summary"])
        assert s["steps"] == 6000 and s["measure_from"] == 4.0
        assert r["efficiency"] == s["efficiency"] and r["rms_error_deg"] == s["rms_tracking_error_deg"]
        assert r["peak_unit_pressure_pa"] > 0 and r["shifts"] >= 0
    assert rows[0]["recruitment.upshift_fraction"] == 0.8
