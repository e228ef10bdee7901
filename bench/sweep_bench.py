"""Benchmark of the design-study engine (not a test; figures depend on the machine's
load, so it prints `uptime` beside them). Every comparison runs interleaved (A B A B ...)
and prints medians:

1. one FMU lift case (28 s, the reduced study's) three ways, interleaved: the bare
   stepping (one `doStep(0, 28)` after initialisation, nothing read), the case with the
   FMU's window metrics (28 `doStep` calls of 1 s, one read: the sweep's default) and the
   per-step loop (one `doStep` per 1 ms step, the trace read every step): each per case
   and as a ratio to the bare stepping;
2. a study of `--cases` 28 s FMU cases: a plain loop in this process (one instance reused,
   reset between cases, without Dask) against hydromuscle-sweep on a LocalCluster of 1
   and of 2 worker processes, interleaved `--rounds` times: cases/s/core, Dask's
   overhead over the plain loop (after the cluster's start-up) and the speed-up 2 vs 1;
3. rig cases (hydromuscle-testbed, --jobs 1 per task), 28 s, on 1 and 2 workers:
   cases/s/core beside the rig's own stepping time (its summary's wall time).

    .venv/bin/python bench/sweep_bench.py [--cases 40] [--rounds 2] [--rig-cases 4]
"""
import argparse
import json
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
    ups = [round(0.70 + 0.28 * i / max(1, n // 5 - 1), 6) for i in range(max(1, n // 5))]
    return f'[[group]]\n[group.parameters]\n"arm.load_mass" = [0.0, 2.27, 4.54, 6.80, 9.07]\n"recruitment.upshift_fraction" = {ups}\n'


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def one_case(s, repeats):
    """Seconds per case: bare stepping, window metrics, per-step loop (interleaved)."""
    d = fmpy.extract(s.archive.path)
    sess = FmuSession(d, spec_of(s.archive))
    wanted = set(s.metrics)
    times = {"bare": [], "window": [], "per_step": []}
    c = s.cases[len(s.cases) // 2]
    window = dict(c.values, **{"metrics.window_start": s.measure_from, "metrics.window_end": s.stop_time})
    for _ in range(repeats):
        t0 = time.perf_counter()
        sess.initialise(c.values, s.stop_time)
        sess.fmu.doStep(0.0, s.stop_time)
        times["bare"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        sess.run(c.values, s.stop_time, s.step, s.measure_from, wanted, s.timeout)
        times["window"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        sess.run(c.values, s.stop_time, s.step, s.measure_from, wanted, s.timeout, per_step=True)
        times["per_step"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        sess.initialise(window, s.stop_time)
        sess.fmu.doStep(0.0, s.stop_time)
        times.setdefault("bare_window", []).append(time.perf_counter() - t0)
    sess.close()
    shutil.rmtree(d, ignore_errors=True)
    return {k: median(v) for k, v in times.items()}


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


def dask_run(s, tmp, workers, tag=""):
    out = Path(tmp) / f"{s.name}-{workers}{tag}"
    t0 = time.perf_counter()
    r = engine.run(s, str(out), workers=workers, quiet=True)
    wall = time.perf_counter() - t0
    assert r["failed"] == 0, r
    import pyarrow.parquet as pq

    t = pq.read_table(out / "results.parquet")
    extra = t.column("rig_summary").to_pylist() if "rig_summary" in t.column_names else []
    return wall, r["wall_s"], sum(t.column("wall_time_s").to_pylist()), extra


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--cases", type=int, default=40)
    a.add_argument("--rounds", type=int, default=2)
    a.add_argument("--repeats", type=int, default=7)
    a.add_argument("--rig-cases", type=int, default=4)
    args = a.parse_args()
    load = lambda: subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()  # noqa: E731
    with tempfile.TemporaryDirectory() as tmp:
        f = study(tmp, "fmu28", grid(args.cases), 28.0, 8.0)
        f.metrics = ["efficiency", "rms_error_deg", "shifts_per_cycle", "peak_unit_pressure", "upshift_lag", "settle_time"]
        print(f"== one 28 s FMU lift case, median of {args.repeats} interleaved [{load()}]")
        m = one_case(f, args.repeats)
        b = m["bare"]
        print(f"bare stepping, doStep(0, 28):           {1e3 * b:7.1f} ms/case  ({1e6 * b / 28000:.2f} us/step)")
        print(f"  the same with the metrics' window:     {1e3 * m['bare_window']:7.1f} ms/case  ({m['bare_window'] / b:.2f}x)")
        print(f"case, window metrics (28 doStep of 1 s): {1e3 * m['window']:7.1f} ms/case  ({m['window'] / b:.2f}x bare; goal <= 1.5x)")
        print(f"case, per-step loop (28000 doStep):      {1e3 * m['per_step']:7.1f} ms/case  ({m['per_step'] / b:.2f}x bare)")
        print(f"== {len(f.cases)} FMU cases of 28 s: plain loop vs hydromuscle-sweep on 1 and 2 workers, {args.rounds} interleaved rounds [{load()}]")
        runs = {"plain": [], "d1": [], "d2": [], "d1_wall": [], "d2_wall": []}
        for k in range(args.rounds):
            runs["plain"].append(plain_loop(f))
            w1, r1, _, _ = dask_run(f, tmp, 1, f"-{k}")
            runs["d1"].append(r1)
            runs["d1_wall"].append(w1)
            w2, r2, _, _ = dask_run(f, tmp, 2, f"-{k}")
            runs["d2"].append(r2)
            runs["d2_wall"].append(w2)
        p, r1, r2 = median(runs["plain"]), median(runs["d1"]), median(runs["d2"])
        n = len(f.cases)
        print(f"plain loop, one process:  {p:6.2f} s  {n / p:6.2f} cases/s/core   (rounds: {', '.join(f'{x:.2f}' for x in runs['plain'])})")
        print(f"sweep, 1 worker:          {r1:6.2f} s  {n / r1:6.2f} cases/s/core   (after start-up; with it {median(runs['d1_wall']):.2f} s)")
        print(f"sweep, 2 workers:         {r2:6.2f} s  {n / r2 / 2:6.2f} cases/s/core   (after start-up; with it {median(runs['d2_wall']):.2f} s)")
        print(f"speed-up 2 vs 1 workers:  {r1 / r2:.2f}x (goal >= 1.8x)")
        print(f"Dask overhead vs plain:   {100 * (r1 - p) / p:+.1f} % (1 worker, after start-up; goal <= 10 %)")
        print(f"[{load()}]")
        binary = ROOT / "target" / "release" / "hydromuscle-testbed"
        if binary.is_file():
            os.environ.setdefault("HYDROMUSCLE_TESTBED", str(binary))
            ups = [round(0.70 + 0.28 * i / max(1, args.rig_cases - 1), 6) for i in range(args.rig_cases)]
            r = study(tmp, "rig28", f'[[group]]\n[group.parameters]\n"recruitment.upshift_fraction" = {ups}\n', 28.0, 8.0, kind="rig")
            print(f"== {len(r.cases)} rig lift cases (28 s, hydromuscle-testbed --jobs 1) [{load()}]")
            for workers in (1, 2):
                wr, rr, cr, summaries = dask_run(r, tmp, workers)
                steps = [(json.loads(x) if isinstance(x, str) else x).get("wall_time") for x in summaries if x]
                bare = median([x for x in steps if isinstance(x, (int, float))]) if any(isinstance(x, (int, float)) for x in steps) else None
                bare_s = f"; the rig's own run {bare:.2f} s per case ({cr / len(r.cases) / bare:.2f}x)" if bare else ""
                print(f"{workers} worker(s): {len(r.cases)} cases in {rr:.2f} s: {len(r.cases) / rr / workers:.3f} cases/s/core ({cr / len(r.cases):.2f} s per case{bare_s})")
        else:
            print(f"== rig cases skipped: {binary} not built")
        print(f"[{load()}]")


if __name__ == "__main__":
    main()
