"""The fibers' drawn shapes of every recorded frame, as `hydromuscle-testbed view` writes
them (one JSON object a line) from the frame log: the testbed's own geometry (the posed
rig's attachment points, the buckled polyline of a slack fiber, testbed/src/rig/buckling.rs),
so that the recording draws exactly what the renderer draws.

First line: `{"format": "hydromuscle fiber shapes v1", "frames": N, "fibers": F,
"urdf": PATH}`; then one line per frame of `frames.csv`, in order:
`{"t": time_s, "fibers": [[x0, y0, z0, x1, y1, z1, ...], ...], "slack": [0|1, ...]}`
(points in m, world frame of the URDF).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import IO

import numpy as np

FORMAT = "hydromuscle fiber shapes v1"


class ShapeStreamError(Exception):
    """A malformed shape stream: `<stdin>:line: message`."""

    def __init__(self, line: int, message: str):
        super().__init__(f"<fiber shapes on stdin>:{line}: {message}")


@dataclass
class FrameShapes:
    time: float
    fibers: list[np.ndarray]  # each (n, 3)
    slack: list[bool]


@dataclass
class Shapes:
    urdf: str
    fibers: int
    frames: list[FrameShapes]


def _json(line: str, n: int) -> dict:
    try:
        v = json.loads(line)
    except json.JSONDecodeError as e:
        raise ShapeStreamError(n, f"not JSON: {e.msg}") from None
    if not isinstance(v, dict):
        raise ShapeStreamError(n, "not a JSON object")
    return v


def read_shapes(stream: IO[str]) -> Shapes:
    """Reads the whole stream (the writer logs nothing before it has all of it)."""
    lines = iter(enumerate(stream, start=1))
    first = next(lines, None)
    if first is None:
        raise ShapeStreamError(1, "empty stream")
    head = _json(first[1], 1)
    if head.get("format") != FORMAT:
        raise ShapeStreamError(1, f"expected format `{FORMAT}`, found `{head.get('format')}`")
    fibers = int(head["fibers"])
    frames = []
    for n, line in lines:
        if not line.strip():
            continue
        v = _json(line, n)
        pts = v.get("fibers", [])
        slack = v.get("slack", [])
        if len(pts) != fibers or len(slack) != fibers:
            raise ShapeStreamError(n, f"{len(pts)} fiber shapes, the stream has {fibers} fibers")
        arrays = []
        for p in pts:
            a = np.asarray(p, dtype=float)
            if a.size < 6 or a.size % 3:
                raise ShapeStreamError(n, f"a fiber of {a.size} coordinates (need 3 per point, 2 points)")
            arrays.append(a.reshape(-1, 3))
        frames.append(FrameShapes(float(v["t"]), arrays, [bool(s) for s in slack]))
    if len(frames) != int(head["frames"]):
        raise ShapeStreamError(
            n if frames else 1, f"{len(frames)} frames, the first line announced {head['frames']}"
        )
    return Shapes(str(head["urdf"]), fibers, frames)
