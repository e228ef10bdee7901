"""The study on Dask: a LocalCluster of two worker processes gives the serial run's
metrics bit for bit; a real scheduler with two `dask worker` processes on 127.0.0.1 (started
and stopped here) runs the same study; a worker killed by its PID mid-study loses no case
and duplicates none; a client killed mid-study is completed by --resume without
recomputing finished cases; an FMU error in one case is a row with its error while the
other cases finish."""
import json
import os
import signal
import subprocess
import sys
import time

import pyarrow.parquet as pq
import pytest

from conftest import ROOT, grid, parts, stop_process, study_file, sweep, wait_for
from hydromuscle_sweep import engine, results
from hydromuscle_sweep.metrics import METRIC_COLUMNS
from hydromuscle_sweep.study import Study

METRICS = [c for cols in METRIC_COLUMNS.values() for c in cols]


def table(out):
    t = results.read(str(out))
    assert t is not None, f"no table in {out}"
    return t.to_pylist()


def metrics_by_key(rows):
    return {r["case_key"]: {m: r[m] for m in METRICS} for r in rows}


def test_local_cluster_of_two_workers_equals_the_serial_run(tmp_path, fmu2):
    p = study_file(tmp_path, grid([2.27, 4.54, 6.80], [0.8, 0.9]), stop=3.0, measure_from=1.0)
    study = Study(p)
    serial = engine.run(study, str(tmp_path / "serial"), workers=0, quiet=True)
    local = engine.run(study, str(tmp_path / "local"), workers=2, quiet=True)
    assert serial["failed"] == local["failed"] == 0 and local["workers"] == 2
    a, b = table(tmp_path / "serial"), table(tmp_path / "local")
    assert len(a) == len(b) == 6
    assert metrics_by_key(a) == metrics_by_key(b)  # bit-identical, every metric
    assert {r["worker"] for r in b} <= {r["worker"] for r in b if r["worker"].startswith("tcp://127.0.0.1")}
    assert all(r["status"] == "ok" and r["error"] is None for r in b)


class Cluster:
    """`dask scheduler` and `dask worker` processes on 127.0.0.1, stopped by `close`."""

    def __init__(self, tmp_path, workers=2, nanny=True):
        self.procs = []
        self.file = tmp_path / "scheduler.json"
        dask = os.path.join(os.path.dirname(sys.executable), "dask")
        log = open(tmp_path / "cluster.log", "w")
        self.procs.append(subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(self.file)], stdout=log, stderr=log))
        wait_for(lambda: self.file.is_file() and self.file.stat().st_size > 0, 60, "the scheduler file")
        time.sleep(0.2)
        self.address = json.loads(self.file.read_text())["address"]
        assert self.address.startswith("tcp://127.0.0.1:")
        self.workers = []
        for i in range(workers):
            cmd = [dask, "worker", self.address, "--host", "127.0.0.1", "--nthreads", "1", "--no-dashboard", "--name", f"w{i}", "--local-directory", str(tmp_path / f"w{i}")]
            if not nanny:
                cmd.append("--no-nanny")
            w = subprocess.Popen(cmd, stdout=log, stderr=log)
            self.procs.append(w)
            self.workers.append(w)
        from distributed import Client

        with Client(self.address, timeout="30s") as c:
            c.wait_for_workers(workers, timeout=60)

    def close(self):
        for p in reversed(self.procs):
            stop_process(p)
        for p in self.procs:
            assert p.poll() is not None, f"process {p.pid} still runs"


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.close()


def test_study_on_a_real_scheduler_with_two_dask_workers(tmp_path, fmu2, cluster):
    p = study_file(tmp_path, grid([2.27, 4.54, 6.80], [0.8, 0.85, 0.9, 0.95]), stop=2.0, measure_from=1.0)
    out = tmp_path / "out"
    r = sweep("run", p, "--out", out, "--scheduler", cluster.address, "-q")
    rows = table(out)
    assert len(rows) == 12 and all(x["status"] == "ok" for x in rows), r.stderr
    assert len({x["worker"] for x in rows}) == 2
    # the same cases serially: the same numbers
    serial = tmp_path / "serial"
    sweep("run", p, "--out", serial, "--workers", "0", "-q")
    assert metrics_by_key(rows) == metrics_by_key(table(serial))


def test_worker_killed_mid_study_loses_no_case_and_duplicates_none(tmp_path, fmu2):
    c = Cluster(tmp_path, nanny=False)
    try:
        p = study_file(tmp_path, grid([2.27, 4.54, 6.80, 9.07], [0.8, 0.85, 0.9, 0.95]), stop=3.0, measure_from=1.0, extra="batch_size = 1")
        out = tmp_path / "out"
        run = subprocess.Popen([sys.executable, "-m", "hydromuscle_sweep.cli", "run", str(p), "--out", str(out), "--scheduler", c.address, "-q"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            wait_for(lambda: len(parts(out)) >= 2, 120, "the first finished cases")
            victim = c.workers[0]
            os.kill(victim.pid, signal.SIGKILL)
            victim.wait(10)
            stdout, stderr = run.communicate(timeout=300)
        finally:
            stop_process(run)
        assert run.returncode == 0, stderr
        rows = table(out)
        keys = [x["case_key"] for x in rows]
        raw = pq.read_table(out / "results.parquet").column("case_key").to_pylist()
        assert len(raw) == len(set(raw)) == 16, "no duplicate rows"
        assert sorted(keys) == sorted(case.key for case in Study(p).cases), "no lost case"
        assert all(x["status"] == "ok" for x in rows), [x["error"] for x in rows if x["error"]]
        survivor = f"tcp://127.0.0.1"
        assert all(x["worker"].startswith(survivor) for x in rows)
    finally:
        c.close()


def test_resume_after_the_client_is_killed_completes_without_recomputing(tmp_path, fmu2):
    p = study_file(tmp_path, grid([2.27, 4.54, 6.80, 9.07], [0.8, 0.85, 0.9, 0.95]), stop=3.0, measure_from=1.0, extra="batch_size = 1")
    out = tmp_path / "out"
    # its own session, so the LocalCluster's processes go with it
    run = subprocess.Popen([sys.executable, "-m", "hydromuscle_sweep.cli", "run", str(p), "--out", str(out), "--workers", "2", "-q"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        wait_for(lambda: len(parts(out)) >= 3, 120, "the first finished cases")
    finally:
        os.killpg(run.pid, signal.SIGKILL)
        run.wait(10)
    before = {x["case_key"]: x["finished_at"] for x in table(out)}
    assert 3 <= len(before) < 16, "killed mid-study"
    again = sweep("run", p, "--out", out, "--workers", "2", "--resume")
    assert f"{len(before)} already in {out}, {16 - len(before)} to run" in again.stdout
    rows = table(out)
    assert len(rows) == 16 and len({x["case_key"] for x in rows}) == 16
    for x in rows:
        if x["case_key"] in before:
            assert x["finished_at"] == before[x["case_key"]], "a finished case was recomputed"
    # resuming a complete table runs nothing
    done = sweep("run", p, "--out", out, "--resume")
    assert "16 already in" in done.stdout and "0 to run" in done.stdout
    # without --resume the folder is refused, the table kept
    r = sweep("run", p, "--out", out, check=False)
    assert r.returncode == 1 and "add --resume" in r.stderr and len(table(out)) == 16


def test_fmu_error_in_one_case_is_a_row_and_the_others_finish(tmp_path, fmu2):
    # an external plant feeding fiber 1 a chord beyond the fully stretched braid: it
    # initialises (the pre-check passes) and the FMU refuses its first step
    body = grid([2.27, 4.54], [0.9]) + """
[[group]]
name = "bad chord"
[group.fixed]
"plant.mode" = 0
"plant.external_chords" = true
[group.parameters]
"fiber[1].chord_input" = [0.5]
"""
    p = study_file(tmp_path, body, stop=2.0, measure_from=1.0)
    out = tmp_path / "out"
    r = sweep("run", p, "--out", out, "--workers", "2", check=False)
    assert r.returncode == 2, r.stderr  # finished, some cases failed
    assert "1 failed" in r.stdout
    rows = table(out)
    assert len(rows) == 3
    bad = [x for x in rows if x["group"] == "bad chord"]
    assert len(bad) == 1 and bad[0]["status"] == "failed"
    assert "doStep at t = 0 s" in bad[0]["error"] and "`fiber[1].chord_input` = 0.5 is out of range" in bad[0]["error"]
    assert bad[0]["efficiency"] is None
    good = [x for x in rows if x["group"] == "vr"]
    assert all(x["status"] == "ok" and x["efficiency"] > 0 for x in good)
