"""A recording read back with the pinned SDK's reader (`rerun.experimental.RrdReader`),
entity by entity, for the tests that compare it with its run folder.

`python -m hydromuscle_recording.readback FILE.rrd ENTITY COMPONENT` prints the entity's
`sim_time` (s) and the component's values as JSON, e.g. `bundle/fiber[1]
LineStrips3D:strips`.
"""

from __future__ import annotations

import functools
import json
import os
import sys

os.environ.setdefault("RERUN_ANALYTICS", "0")

import rerun as rr  # noqa: E402
import rerun.experimental as rrx  # noqa: E402

from .writer import TIMELINE  # noqa: E402


def entity_path(*parts: str) -> str:
    """The stored path of `parts` (each escaped as the writer escapes it)."""
    return "/" + "/".join(rr.escape_entity_path_part(p) for p in parts)


@functools.lru_cache(maxsize=4)
def temporal_batches(rrd: str) -> dict[str, list]:
    """Every temporal chunk of the file, as Arrow record batches by entity path (the file
    is read once)."""
    out: dict[str, list] = {}
    for chunk in rrx.RrdReader(rrd).stream():
        if not chunk.is_static:
            out.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return out


def read_column(rrd: str, path: str, component: str) -> tuple[list[float], list]:
    """Times (s) and values of `component` on the timeline of entity `path`, in time
    order, from every temporal chunk of that entity."""
    rows = []
    for batch in temporal_batches(rrd).get(path, []):
        if component not in batch.schema.names:
            continue
        times = batch.column(TIMELINE).cast("int64").to_pylist()
        values = batch.column(component).to_pylist()
        rows.extend(zip(times, values))
    rows.sort(key=lambda r: r[0])
    return [t * 1e-9 for t, _ in rows], [v for _, v in rows]


def main(argv: list[str]) -> int:
    rrd, entity, component = argv
    parts = [p for p in entity.split("/") if p]
    times, values = read_column(rrd, entity_path(*parts), component)
    json.dump({"times": times, "values": values}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
