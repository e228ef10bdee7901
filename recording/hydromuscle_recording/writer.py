"""Logs a run folder (and the fibers' drawn shapes) to a Rerun recording on the
simulation-time timeline `sim_time` (s).

The time series take the archives' variable names (modelDescription.xml of the FMUs) and
carry their unit in their series name; each is logged from the run folder's own column:

| entity `series/...`   | column (file)                        | unit   |
|-----------------------|--------------------------------------|--------|
| `arm.angle`           | `angle_deg` (timeseries.csv)         | deg    |
| `reference.angle`     | `reference_deg` (timeseries.csv)     | deg    |
| `unit[k].pressure`    | `unitk_pressure_Pa` (timeseries.csv) | Pa     |
| `unit[k].valve_command` | `unitk_valve_command_V` (timeseries.csv) | V  |
| `recruitment.level`   | `recruitment_level` (timeseries.csv) | units  |
| `supply.rail_pressure`| `supply_pressure_Pa` (timeseries.csv)| Pa     |
| `supply.flow`         | `supply_flow_m3_s` (timeseries.csv)  | m^3/s  |
| `bundle.tension`      | `bundle_tension_N` (timeseries.csv)  | N      |
| `power.fluid`         | `fluid_power_W` (timeseries.csv)     | W      |
| `power.mechanical`    | `mechanical_power_W` (timeseries.csv)| W      |
| `energy.positive_work`| `positive_work_J` (frames.csv, Eq 2.19) | J   |
| `energy.supply`       | `fluid_energy_J` (frames.csv, Eq 2.20)  | J   |
| `efficiency.total`    | `efficiency` (frames.csv, Eq 2.16)   | 1      |

A column the folder does not hold (a driver that reports no such channel, a log written
before a column existed) is left out, never invented.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from rerun.urdf import UrdfTree

from .run_folder import RunFolder
from .shapes import Shapes

TIMELINE = "sim_time"
APPLICATION_ID = "hydromuscle"
# One colour per motor unit (fiber i is in unit i // fibers_per_unit), RGB.
UNIT_COLOURS = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
]
FIBER_RADIUS_M = 0.004
# The URDF's root link, whose frame is the testbed's world frame.
ROOT_FRAME = "frame"

# (entity name, column, file, unit, scale from the column's unit)
TIMESERIES = [
    ("arm.angle", "angle_deg", "timeseries", "deg", 1.0),
    ("reference.angle", "reference_deg", "timeseries", "deg", 1.0),
    ("recruitment.level", "recruitment_level", "timeseries", "units", 1.0),
    ("supply.rail_pressure", "supply_pressure_Pa", "timeseries", "Pa", 1.0),
    ("supply.flow", "supply_flow_m3_s", "timeseries", "m^3/s", 1.0),
    ("bundle.tension", "bundle_tension_N", "timeseries", "N", 1.0),
    ("power.fluid", "fluid_power_W", "timeseries", "W", 1.0),
    ("power.mechanical", "mechanical_power_W", "timeseries", "W", 1.0),
    ("energy.positive_work", "positive_work_J", "frames", "J", 1.0),
    ("energy.supply", "fluid_energy_J", "frames", "J", 1.0),
    ("efficiency.total", "efficiency", "frames", "1", 1.0),
]


def series_columns(run: RunFolder) -> list[tuple[str, str, str, str, float]]:
    """The series this run folder holds: the fixed ones and each unit's two."""
    out = list(TIMESERIES)
    for k in run.units():
        out.append((f"unit[{k}].pressure", f"unit{k}_pressure_Pa", "timeseries", "Pa", 1.0))
        out.append((f"unit[{k}].valve_command", f"unit{k}_valve_command_V", "timeseries", "V", 1.0))
    tables = {"timeseries": run.timeseries, "frames": run.frames}
    return [s for s in out if tables[s[2]].has(s[1])]


def unit_colour(unit: int, slack: bool) -> tuple[int, int, int]:
    """The motor unit's colour; a buckled (slack) fiber is drawn pale."""
    r, g, b = UNIT_COLOURS[unit % len(UNIT_COLOURS)]
    if slack:
        return tuple(int(0.35 * c + 0.65 * 225) for c in (r, g, b))
    return (r, g, b)


def series_path(name: str) -> str:
    return "/series/" + rr.escape_entity_path_part(name)


def blueprint(run: RunFolder) -> rrb.Blueprint:
    units = run.units()
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(
                name="rig",
                origin="/",
                contents=["/**", "- /series/**"],
                # from the front (-y), the whole rig: elbow at the origin, arm along +x
                eye_controls=rrb.EyeControls3D(
                    position=(0.12, -1.05, 0.12), look_target=(0.08, 0.0, 0.0)
                ),
            ),
            rrb.Vertical(
                rrb.TimeSeriesView(
                    name="arm angle and reference (deg)",
                    contents=[series_path("arm.angle"), series_path("reference.angle")],
                ),
                rrb.TimeSeriesView(
                    name="unit pressures (Pa)",
                    contents=[series_path(f"unit[{k}].pressure") for k in units],
                ),
                rrb.TimeSeriesView(
                    name="recruitment level",
                    contents=[series_path("recruitment.level")],
                ),
                rrb.Tabs(
                    rrb.TextDocumentView(name="summary", origin="/summary"),
                    rrb.TextDocumentView(name="scenario", origin="/scenario"),
                ),
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(timeline=TIMELINE, play_state="paused", state="expanded"),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
    )


def log_series(rec: rr.RecordingStream, run: RunFolder) -> None:
    tables = {"timeseries": run.timeseries, "frames": run.frames}
    for name, column, table, unit, scale in series_columns(run):
        t = tables[table]
        values = t.col(column) * scale
        times = t.col("time_s")
        keep = ~np.isnan(values)
        path = series_path(name)
        rec.log(path, rr.SeriesLines(names=f"{name} [{unit}]"), static=True)
        rec.send_columns(
            path,
            indexes=[rr.TimeColumn(TIMELINE, duration=times[keep])],
            columns=rr.Scalars.columns(scalars=values[keep]),
        )


def log_rig(rec: rr.RecordingStream, run: RunFolder, urdf: Path) -> None:
    """The URDF once (static), then its two free joints at every recorded frame."""
    rec.log_file_from_path(urdf, static=True)
    tree = UrdfTree.from_file_path(urdf)
    times = rr.TimeColumn(TIMELINE, duration=run.frames.col("time_s"))
    for joint, column in (("elbow", "angle_rad"), ("carriage", "carriage_m")):
        j = tree.get_joint_by_name(joint)
        values = run.frames.col(column).tolist()
        rec.send_columns(
            "transforms/" + joint, indexes=[times], columns=j.compute_transform_columns(values, clamp=False)
        )


def log_fibers(rec: rr.RecordingStream, run: RunFolder, shapes: Shapes) -> None:
    """Each fiber's line strip at every frame, sent as one column per fiber."""
    per_unit = max(run.fibers_per_unit(), 1)
    times = rr.TimeColumn(TIMELINE, duration=[f.time for f in shapes.frames])
    n = len(shapes.frames)
    for i in range(shapes.fibers):
        unit = i // per_unit
        name = f"fiber[{i + 1}]"
        slack = [f.slack[i] for f in shapes.frames]
        rec.log(
            "bundle/" + rr.escape_entity_path_part(name),
            rr.LineStrips3D.from_fields(radii=FIBER_RADIUS_M, show_labels=False),
            # points in the rig's world: the URDF's root link `frame` (elbow at the origin)
            rr.CoordinateFrame(ROOT_FRAME),
            static=True,
        )
        columns = rr.LineStrips3D.columns(
            strips=[f.fibers[i] for f in shapes.frames],
            colors=[unit_colour(unit, s) for s in slack],
            labels=[f"{name} unit[{unit + 1}] {'buckled' if s else 'taut'}" for s in slack],
        ).partition([1] * n)
        rec.send_columns("bundle/" + rr.escape_entity_path_part(name), indexes=[times], columns=columns)


def log_text(rec: rr.RecordingStream, run: RunFolder, scenario: Path | None) -> None:
    rec.log(
        "summary",
        rr.TextDocument(f"```json\n{run.summary_text}\n```", media_type=rr.MediaType.MARKDOWN),
        static=True,
    )
    text = scenario.read_text() if scenario is not None else "(the scenario file was not found)"
    title = str(scenario) if scenario is not None else run.name
    rec.log(
        "scenario",
        rr.TextDocument(f"# {title}\n\n```toml\n{text}\n```", media_type=rr.MediaType.MARKDOWN),
        static=True,
    )


def check_shapes(run: RunFolder, shapes: Shapes) -> None:
    """The stream must describe the frame log's own frames."""
    times = run.frames.col("time_s")
    if len(shapes.frames) != len(times) or shapes.fibers != run.fibers():
        raise ValueError(
            f"{run.frames.path}: {len(times)} frames of {run.fibers()} fibers, the shape "
            f"stream {len(shapes.frames)} frames of {shapes.fibers}"
        )
    for n, (f, t) in enumerate(zip(shapes.frames, times)):
        if abs(f.time - t) > 1e-12 * max(1.0, abs(t)):
            raise ValueError(f"{run.frames.path}: frame {n + 1} at {t} s, the shape stream at {f.time} s")


def make_recording(run: RunFolder, shapes: Shapes, scenario: Path | None) -> rr.RecordingStream:
    """A recording stream (not yet sent anywhere) named after the run."""
    check_shapes(run, shapes)
    return rr.RecordingStream(APPLICATION_ID, recording_id=run.name, send_properties=False)


def log_all(rec: rr.RecordingStream, run: RunFolder, shapes: Shapes, scenario: Path | None) -> None:
    rec.send_blueprint(blueprint(run), make_active=True, make_default=True)
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    log_text(rec, run, scenario)
    log_rig(rec, run, Path(shapes.urdf))
    log_fibers(rec, run, shapes)
    log_series(rec, run)
    rec.flush()
