"""The recording of the main command's run, the 4.54 kg lift through the FMI 3 archive
(`hydromuscle-testbed run ... --rerun`), read back with the pinned SDK's reader and
compared with its run folder: one arm pose per frame of frames.csv at its times, the arm
angle and every motor unit's pressure and valve command equal to timeseries.csv as
printed, the energies equal to frames.csv; and `rerun rrd verify` of the pinned CLI
accepts the file. Needs build/fmu/ (scripts/build-fmu.sh) and the testbed binary.
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import pytest

from hydromuscle_recording.readback import entity_path, read_column

ROOT = Path(__file__).resolve().parents[2]
VENV_BIN = Path(sys.executable).parent


def table(path: Path) -> dict[str, list[str]]:
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return {name: [r[i] for r in rows[1:]] for i, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def lift(tmp_path_factory):
    # the scenario names its archive relative to itself: build/fmu/
    fmu_dir = ROOT / "build/fmu"
    if not (fmu_dir / "HydraulicMuscleBundle-fmi3.fmu").is_file():
        pytest.fail(f"{fmu_dir} has no archives: run scripts/build-fmu.sh")
    exe = Path(os.environ.get("HYDROMUSCLE_TESTBED", ROOT / "target/release/hydromuscle-testbed"))
    out = tmp_path_factory.mktemp("lift")
    r = subprocess.run(
        [exe, "run", ROOT / "scenarios/ch2_lift_4.54kg_vr.toml", "--out", out, "--no-plots",
         "-q", "--rerun"],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "open it with: hydromuscle-testbed view" in r.stdout, r.stdout
    run = out / "ch2_lift_4.54kg_vr"
    return run, str(run / "recording.rrd")


def test_the_recording_has_one_pose_per_frame_at_the_frame_log_s_times(lift):
    run, rrd = lift
    frames = table(run / "frames.csv")
    for joint in ("elbow", "carriage"):
        times, _ = read_column(rrd, entity_path("transforms", joint), "Transform3D:quaternion"
                               if joint == "elbow" else "Transform3D:translation")
        assert len(times) == len(frames["time_s"])
        assert all(abs(t - float(f)) < 1e-9 for t, f in zip(times, frames["time_s"]))
    for name, column in (("energy.positive_work", "positive_work_J"),
                         ("energy.supply", "fluid_energy_J")):
        _, values = read_column(rrd, entity_path("series", name), "Scalars:scalars")
        assert [v[0] for v in values] == [float(x) for x in frames[column]]


def test_angle_and_unit_pressures_equal_the_time_series_as_printed(lift):
    run, rrd = lift
    ts = table(run / "timeseries.csv")
    checked = [("arm.angle", "angle_deg")]
    k = 1
    while f"unit{k}_pressure_Pa" in ts:
        checked += [(f"unit[{k}].pressure", f"unit{k}_pressure_Pa"),
                    (f"unit[{k}].valve_command", f"unit{k}_valve_command_V")]
        k += 1
    assert k == 4, "the lift has three motor units"
    for name, column in checked:
        times, values = read_column(rrd, entity_path("series", name), "Scalars:scalars")
        assert len(values) == len(ts[column]), name
        assert [v[0] for v in values] == [float(x) for x in ts[column]], name
        assert [round(t, 6) for t in times] == [float(x) for x in ts["time_s"]], name


def test_the_pinned_cli_verifies_the_file(lift):
    _, rrd = lift
    r = subprocess.run([VENV_BIN / "rerun", "rrd", "verify", rrd], capture_output=True,
                       text=True, env={**os.environ, "RERUN_ANALYTICS": "0"})
    assert r.returncode == 0 and "verified without error" in r.stdout + r.stderr, r.stderr
