"""A run folder read for a recording: `frames.csv` (the frame log), `timeseries.csv`,
`summary.json`. Columns are found by name, never by position, so that a log with more
columns (more fibers, more units, columns appended by a later version) reads the same.
Every error names the file and, where there is one, the line.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

FRAMES_FILE = "frames.csv"
TIMESERIES_FILE = "timeseries.csv"
SUMMARY_FILE = "summary.json"
# The first line of a frame log this recorder reads (testbed/src/run/frames.rs).
FRAME_LOG_FORMAT = "# hydromuscle-testbed frame log v1"


class RunFolderError(Exception):
    """A run folder that cannot be recorded: `path:line: message`."""

    def __init__(self, path: Path, line: int | None, message: str):
        where = f"{path}:{line}" if line is not None else f"{path}"
        super().__init__(f"{where}: {message}")


@dataclass
class Table:
    """A CSV file read by column name; an empty cell is NaN (a value not reported)."""

    path: Path
    header_line: int
    columns: list[str]
    data: np.ndarray  # rows x columns
    meta: dict[str, str] = field(default_factory=dict)

    def has(self, name: str) -> bool:
        return name in self.columns

    def col(self, name: str) -> np.ndarray:
        if name not in self.columns:
            raise RunFolderError(self.path, self.header_line, f"the header has no column `{name}`")
        return self.data[:, self.columns.index(name)]

    def rows(self) -> int:
        return self.data.shape[0]


def _cell(path: Path, n: int, column: str, text: str) -> float:
    text = text.strip()
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise RunFolderError(path, n, f"`{text}` in column `{column}` is not a number") from None


def read_table(path: Path, expect_format: str | None = None) -> Table:
    """Reads a CSV with optional leading `# key = value` lines; every row must have as
    many cells as the header (a truncated last row is an error naming its line)."""
    if not path.is_file():
        raise RunFolderError(path, None, "no such file")
    lines = path.read_text().splitlines()
    if not lines:
        raise RunFolderError(path, None, "the file is empty")
    if expect_format is not None and lines[0].rstrip() != expect_format:
        raise RunFolderError(
            path,
            1,
            f"expected `{expect_format}`, found `{lines[0]}`: the folder was written by "
            "another version of hydromuscle-testbed; run the scenario again",
        )
    meta: dict[str, str] = {}
    i = 0
    while i < len(lines) and lines[i].startswith("#"):
        key, eq, value = lines[i][1:].partition("=")
        if eq and i > 0 or (eq and expect_format is None):
            meta[key.strip()] = value.strip()
        i += 1
    if i == len(lines):
        raise RunFolderError(path, None, "no column header")
    header_line = i + 1
    columns = [c.strip() for c in lines[i].split(",")]
    rows = []
    for n, line in enumerate(lines[i + 1 :], start=header_line + 1):
        if not line.strip():
            continue
        cells = line.split(",")
        if len(cells) != len(columns):
            raise RunFolderError(
                path,
                n,
                f"{len(cells)} cells, the header has {len(columns)} columns "
                "(a truncated file: the run was cut off while writing it)",
            )
        rows.append([_cell(path, n, c, t) for c, t in zip(columns, cells)])
    if not rows:
        raise RunFolderError(path, None, "the file holds no rows")
    return Table(path, header_line, columns, np.array(rows, dtype=float), meta)


@dataclass
class RunFolder:
    """What a recording is made of."""

    path: Path
    frames: Table
    timeseries: Table
    summary: dict
    summary_text: str

    @property
    def name(self) -> str:
        return self.summary.get("name") or self.frames.meta.get("name", "").strip('"')

    def fibers(self) -> int:
        return int(self.frames.meta.get("fibers", "0"))

    def fibers_per_unit(self) -> int:
        return int(self.frames.meta.get("fibers_per_unit", "1"))

    def units(self) -> list[int]:
        """The motor units k = 1.. whose `unitk_pressure_Pa` the frame log holds."""
        out = []
        while self.frames.has(f"unit{len(out) + 1}_pressure_Pa"):
            out.append(len(out) + 1)
        return out


def read_run_folder(run_dir: Path) -> RunFolder:
    """Reads and checks everything a recording needs before anything is written."""
    if not run_dir.is_dir():
        raise RunFolderError(run_dir, None, "no such run folder")
    for name in (FRAMES_FILE, TIMESERIES_FILE, SUMMARY_FILE):
        if not (run_dir / name).is_file():
            raise RunFolderError(
                run_dir / name,
                None,
                "missing: the folder is not a finished run folder of hydromuscle-testbed "
                "(run the scenario with `hydromuscle-testbed run`)",
            )
    frames = read_table(run_dir / FRAMES_FILE, FRAME_LOG_FORMAT)
    for key in ("fibers", "record_fps"):
        if key not in frames.meta:
            raise RunFolderError(frames.path, None, f"no `# {key} = ...` line")
    timeseries = read_table(run_dir / TIMESERIES_FILE)
    summary_path = run_dir / SUMMARY_FILE
    text = summary_path.read_text()
    try:
        summary = json.loads(text)
    except json.JSONDecodeError as e:
        raise RunFolderError(summary_path, e.lineno, f"not JSON: {e.msg}") from None
    return RunFolder(run_dir, frames, timeseries, summary, text)
