"""Benchmark of the design-study engine (not a test; figures depend on the machine's
load, so it prints `uptime` beside them):

1. a 200-case FMU study (the sec 2.6.1 lift, 8 s: ramp + one cycle) run by a plain fmpy
   loop in this process (one instance reused, reset between cases: the efficient loop
   the workers run, without Dask), then by hydromuscle-sweep on a LocalCluster of 1 and
   of 2 worker processes: speed-up 2 vs 1 and the per-case overhead against the plain
   loop (with and without the cluster's start-up);
2. cases per second per core of full 28 s lift cases, FMU and rig (hydromuscle-testbed,
   --jobs 1 per task) on 2 workers.

    .venv/bin/python bench/sweep_bench.py [--cases 200] [--rig-cases 8]
"""
import argparse
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import fmpy

from hydromuscle_sweep import engine
from hydromuscle_sweep.fmu_case import FmuSession, spec_of
from hydromuscle_sweep.study import Study

ROOT = Path(__file__).resolve().parents[1]
FIXED = """
[fixed]
"controller.gain_source" = 1
"controller.gain_set" = 1
"""


def study(tmp, name, body, stop, measure_from, kind="fmu"):
    head = f'archive = "{ROOT}/build/fmu/HydraulicMuscleBundle-fmi2.fmu"' if kind == "fmu" else f'kind = "rig"\nscenario = "{ROOT}/scenarios/ch2_lift_4.54kg_vr.toml"\narchive = "{ROOT}/build/fmu/HydraulicMuscleBundle-fmi3.fmu"'
    p = Path(tmp) / f"{name}.toml"
    p.write_text(f'[study]\nname = "{name}"\n{head}\nstop_time = {stop}\nstep = 0.001\nmeasure_from = {measure_from}\n{FIXED if kind == "fmu" else ""}\n{body}')
    return Study(p)


def grid(n):
    ups = [round(0.70 + 0.28 * i / (n // 5 - 1), 6) for i in range(n // 5)]
    return f'[[group]]\n[group.parameters]\n"arm.load_mass" = [0.0, 2.27, 4.54, 6.80, 9.07]\n"recruitment.upshift_fraction" = {ups}\n'


def plain_loop(s):
    d = fmpy.extract(s.archive.path)
    t0 = time.perf_counter()
    sess = FmuSession(d, spec_of(s.archive))
    for c in s.cases:
        sess.run(c.values, s.stop_time, s.step, s.measure_from, set(s.metrics), s.timeout)
    sess.close()
    dt = time.perf_counter() - t0
    shutil.rmtree(d, ignore_errors=True)
    return dt


def dask_run(s, tmp, workers):
    out = Path(tmp) / f"{s.name}-{workers}"
    t0 = time.perf_counter()
    r = engine.run(s, str(out), workers=workers, quiet=True)
    wall = time.perf_counter() - t0
    assert r["failed"] == 0, r
    import pyarrow.parquet as pq

    cases = pq.read_table(out / "results.parquet").column("wall_time_s").to_pylist()
    return wall, r["wall_s"], sum(cases)


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--cases", type=int, default=200)
    a.add_argument("--rig-cases", type=int, default=8)
    args = a.parse_args()
    load = lambda: subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()  # noqa: E731
    with tempfile.TemporaryDirectory() as tmp:
        s = study(tmp, "bench200", grid(args.cases), 8.0, 4.0)
        print(f"== {len(s.cases)} FMU cases of 8 s (8000 steps) [{load()}]")
        plain = plain_loop(s)
        print(f"plain fmpy loop, one process:        {plain:7.2f} s  ({1e3 * plain / len(s.cases):.1f} ms/case)")
        w1, r1, c1 = dask_run(s, tmp, 1)
        print(f"hydromuscle-sweep, 1 worker:         {w1:7.2f} s  (cases {r1:.2f} s after start-up; sum of case times {c1:.2f} s)")
        w2, r2, c2 = dask_run(s, tmp, 2)
        print(f"hydromuscle-sweep, 2 workers:        {w2:7.2f} s  (cases {r2:.2f} s after start-up; sum of case times {c2:.2f} s)")
        print(f"speed-up 2 vs 1 workers:             {w1 / w2:.2f}x whole run, {r1 / r2:.2f}x cases")
        print(f"per-case overhead vs the plain loop: {100 * (r1 - plain) / plain:+.1f} % (1 worker, after start-up), {100 * (w1 - plain) / plain:+.1f} % with start-up; {1e3 * (r1 - plain) / len(s.cases):+.2f} ms/case")
        print(f"[{load()}]")
        f = study(tmp, "fmu28", grid(10), 28.0, 8.0)
        wf, rf, cf = dask_run(f, tmp, 2)
        print(f"== FMU lift cases (28 s): {len(f.cases)} on 2 workers in {rf:.2f} s: {len(f.cases) / rf / 2:.2f} cases/s/core ({cf / len(f.cases):.2f} s per case on its worker)")
        binary = ROOT / "target" / "release" / "hydromuscle-testbed"
        if binary.is_file():
            os.environ.setdefault("HYDROMUSCLE_TESTBED", str(binary))
            ups = [round(0.70 + 0.28 * i / max(1, args.rig_cases - 1), 6) for i in range(args.rig_cases)]
            r = study(tmp, "rig28", f'[[group]]\n[group.parameters]\n"recruitment.upshift_fraction" = {ups}\n', 28.0, 8.0, kind="rig")
            wr, rr, cr = dask_run(r, tmp, 2)
            print(f"== rig lift cases (28 s, hydromuscle-testbed --jobs 1): {len(r.cases)} on 2 workers in {rr:.2f} s: {len(r.cases) / rr / 2:.3f} cases/s/core ({cr / len(r.cases):.2f} s per case)")
        else:
            print(f"== rig cases skipped: {binary} not built")
        print(f"[{load()}]")


if __name__ == "__main__":
    main()
