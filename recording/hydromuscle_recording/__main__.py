"""`python -m hydromuscle_recording write RUN_DIR --out FILE.rrd [--scenario FILE]
[--connect URL]`: the recording of a run folder, the fibers' drawn shapes read from
standard input (`hydromuscle-testbed view` feeds them). Everything is read and checked
before anything is written; the file appears only when it is complete (written beside it,
then renamed). `--connect` sends the recording to a viewer that is already open instead of
(or besides) the file. Anonymous usage data of the SDK is switched off.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

# the SDK reads this when it starts: no usage data leaves the machine
os.environ.setdefault("RERUN_ANALYTICS", "0")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m hydromuscle_recording")
    sub = p.add_subparsers(dest="command", required=True)
    w = sub.add_parser("write", help="write the recording of a run folder")
    w.add_argument("run_dir", type=Path)
    w.add_argument("--out", type=Path, help="the .rrd file to write")
    w.add_argument("--scenario", type=Path, help="the scenario file, shown as text")
    w.add_argument("--connect", help="also send it to an open viewer at this gRPC URL")
    a = p.parse_args(argv)
    if a.out is None and a.connect is None:
        p.error("give --out FILE.rrd and/or --connect URL")

    # standard input is drained first, whatever fails after: the feeding process (the
    # testbed) must never write into a closed pipe
    from .shapes import ShapeStreamError, read_shapes

    started = time.perf_counter()
    try:
        shapes = read_shapes(sys.stdin)
    except ShapeStreamError as e:
        sys.stdin.read()
        print(f"error: {e}", file=sys.stderr)
        return 2
    from .run_folder import RunFolderError, read_run_folder
    from .writer import log_all, make_recording

    try:
        run = read_run_folder(a.run_dir)
        rec = make_recording(run, shapes, a.scenario)
    except (RunFolderError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    partial = None
    if a.out is not None:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        partial = a.out.with_name(f".{a.out.name}.partial")
        rec.save(partial)
    if a.connect is not None:
        if partial is not None:
            rec.set_sinks(rr_file_sink(partial), rr_grpc_sink(a.connect))
        else:
            rec.connect_grpc(a.connect)
    try:
        log_all(rec, run, shapes, a.scenario)
        rec.disconnect()
    except BaseException:
        if partial is not None:
            partial.unlink(missing_ok=True)
        raise
    if partial is not None:
        partial.replace(a.out)
        size = a.out.stat().st_size
        print(
            f"recording: {a.out} ({size / 1e6:.1f} MB, {len(shapes.frames)} frames, "
            f"{time.perf_counter() - started:.1f} s)"
        )
    return 0


def rr_file_sink(path: Path):
    import rerun as rr

    return rr.FileSink(str(path))


def rr_grpc_sink(url: str):
    import rerun as rr

    return rr.GrpcSink(url)


if __name__ == "__main__":
    sys.exit(main())
