"""Runs a study on Dask distributed: a ``LocalCluster`` of worker processes (one thread
each) by default, or any running cluster by scheduler address (``--scheduler`` or
``DASK_SCHEDULER_ADDRESS``: ``dask scheduler`` / ``dask worker`` on the nodes, or
dask-jobqueue on SLURM/PBS). ``workers = 0`` runs the cases serially in this process
(same code, no Dask) for comparison and debugging.

The archive goes to the workers in a :class:`~hydromuscle_sweep.worker.ArchivePlugin`;
cases go in batches (``batch_size``, or about four batches per worker, at most 8 cases
each). Results are written as each batch finishes; a worker that dies mid-batch has its
batch rerun elsewhere by the scheduler (``distributed.scheduler.allowed-failures``
times), and a batch that is lost for good still writes a failed row per case.
"""

import math
import os
import shutil
import threading
import time

from . import precheck, results
from .errors import SweepError
from .fmu_case import spec_of
from .progress import Progress
from .worker import ArchivePlugin, install, run_batch

#: Retries of a batch whose task raised (run_batch turns case errors into rows, so this
#: covers infrastructure errors only; a worker's death is the scheduler's allowed-failures).
TASK_RETRIES = 2


def settings_of(study):
    """What every task needs besides its cases (plain data)."""
    s = {
        "stop_time": study.stop_time,
        "step": study.step,
        "measure_from": study.measure_from,
        "metrics": study.metrics,
        "timeout": study.timeout,
        "testbed": study.testbed,
    }
    if study.kind == "rig":
        s["scenario"] = study.scenario
    return s


def plugin_name(study):
    """The worker plugin's name: one per archive content."""
    return f"hydromuscle-sweep-{study.archive.sha256[:16]}"


def _payload(c):
    return {"key": c.key, "values": c.values, "scenario": c.scenario}


def _row(study, case, r):
    row = {"case_key": case.key, "case_index": case.index, "group": case.group}
    for n in study.parameter_columns():
        row[n] = study.effective(case, n)
    row.update(r.get("metrics", {}))
    row.update(status=r["status"], error=r.get("error"), wall_time_s=r.get("wall_time_s"), worker=r.get("worker"))
    row["finished_at"] = int(time.time() * 1000)
    if study.kind == "rig":
        row["rig_summary"] = r.get("rig_summary")
    return row


def batch_size(study, n_todo, n_workers):
    """Cases per task: the study's, else about four tasks per worker, 1..8 cases."""
    if study.batch_size:
        return study.batch_size
    return max(1, min(8, math.ceil(n_todo / max(1, 4 * n_workers))))


def todo_cases(study, out, resume, retry_failed):
    """(cases to run, rows already in the table)."""
    table = results.read(out)
    if table is not None and not resume:
        raise SweepError(f"{out} already holds results ({table.num_rows} rows): add --resume to complete them, or choose another --out")
    done = {}
    if table is not None:
        for k, st in zip(table.column("case_key").to_pylist(), table.column("status").to_pylist()):
            done[k] = st
    todo = [c for c in study.cases if c.key not in done or (retry_failed and done[c.key] != "ok")]
    return todo, done


def run(study, out, scheduler=None, workers=None, resume=False, retry_failed=False, quiet=False, log=print):
    """Runs the cases of `study` not yet in `out`'s table; returns a summary dict."""
    os.makedirs(out, exist_ok=True)
    todo, done = todo_cases(study, out, resume, retry_failed)
    check_s = precheck.check(study, todo) if todo else 0.0
    results.write_meta(out, study, len(study.cases))
    writer = results.Writer(out, study)
    by_key = {c.key: c for c in study.cases}
    summary = {"cases": len(study.cases), "skipped": len(study.cases) - len(todo), "ran": 0, "failed": 0, "precheck_s": check_s}
    if not quiet:
        log(f"sweep: {study.name}: {len(study.cases)} cases, {summary['skipped']} already in {out}, {len(todo)} to run (checked in {check_s:.1f} s)")
    if not todo:
        writer.compact()
        return summary
    settings = settings_of(study)
    t0 = time.perf_counter()
    progress = Progress(len(todo), quiet=quiet)
    try:
        if workers == 0 and scheduler is None:
            _run_serial(study, todo, settings, writer, by_key, progress, summary)
        else:
            _run_dask(study, todo, settings, writer, by_key, progress, summary, scheduler, workers, log, quiet)
    finally:
        progress.close()
        writer.compact()
    summary["wall_s"] = time.perf_counter() - t0
    if not quiet:
        log(f"sweep: {summary['ran']} cases in {summary['wall_s']:.1f} s on {summary.get('workers', 1)} workers, {summary['failed']} failed; table {os.path.join(out, results.RESULTS)}")
    return summary


def _record(study, rows_in, writer, by_key, progress, summary):
    rows = [_row(study, by_key[r["case_key"]], r) for r in rows_in]
    writer.write(rows)
    failed = sum(1 for r in rows if r["status"] != "ok")
    summary["ran"] += len(rows)
    summary["failed"] += failed
    progress.advance(len(rows) - failed, failed)


def _run_serial(study, todo, settings, writer, by_key, progress, summary):
    import tempfile

    name = plugin_name(study)
    root = tempfile.mkdtemp(prefix="hydromuscle-sweep-serial-")
    try:
        install(name, study.archive.file_name, study.archive.data, spec_of(study.archive), root)
        n = batch_size(study, len(todo), 1)
        for i in range(0, len(todo), n):
            batch = todo[i : i + n]
            _record(study, run_batch(name, study.kind, [_payload(c) for c in batch], settings), writer, by_key, progress, summary)
    finally:
        from .worker import _ARCHIVES, close_sessions

        close_sessions(name)
        _ARCHIVES.pop(name, None)
        shutil.rmtree(root, ignore_errors=True)
    summary["workers"] = 0


def _connect(scheduler, workers, study, log, quiet):
    from distributed import Client, LocalCluster

    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    if address:
        try:
            client = Client(address, timeout="20s")
        except (OSError, TimeoutError) as e:
            raise SweepError(f"cannot reach the Dask scheduler at {address}: {e}") from None
        try:
            client.wait_for_workers(1, timeout=60)
        except TimeoutError:
            client.close()
            raise SweepError(f"the scheduler at {address} has no workers after 60 s (start some: dask worker {address} --nthreads 1)") from None
        return client, None
    n = workers or os.cpu_count() or 1
    if study.kind == "rig" and "HYDROMUSCLE_TESTBED" not in os.environ:
        local = _local_testbed()
        if local:
            os.environ["HYDROMUSCLE_TESTBED"] = local  # inherited by the worker processes
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50 if quiet else 40)
    return Client(cluster), cluster


def _local_testbed():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(root, "target"))
    p = os.path.join(target, "release", "hydromuscle-testbed")
    return p if os.access(p, os.X_OK) else None


def _run_dask(study, todo, settings, writer, by_key, progress, summary, scheduler, workers, log, quiet):
    from distributed import as_completed

    client, cluster = _connect(scheduler, workers, study, log, quiet)
    stop = threading.Event()
    try:
        name = plugin_name(study)
        client.register_plugin(ArchivePlugin(name, study.archive.file_name, study.archive.data, spec_of(study.archive)), name=name)
        info = client.scheduler_info(n_workers=-1) if _takes_n_workers(client) else client.scheduler_info()
        n_workers = len(info["workers"])
        threads = {w: d.get("nthreads", 1) for w, d in info["workers"].items()}
        summary["workers"] = n_workers
        n = batch_size(study, len(todo), n_workers)
        futures, members = [], {}
        for i in range(0, len(todo), n):
            batch = todo[i : i + n]
            key = f"hydromuscle-sweep-{batch[0].key}-{len(batch)}"
            f = client.submit(run_batch, name, study.kind, [_payload(c) for c in batch], settings, key=key, pure=False, retries=TASK_RETRIES)
            futures.append(f)
            members[f.key] = batch

        def poll():
            while not stop.wait(1.0):
                try:
                    # the first nthreads tasks a worker holds are executing, the rest wait
                    proc = client.processing()
                    running = 0
                    for w, ks in proc.items():
                        ks = [k for k in ks if k in members][: threads.get(w, 1)]
                        running += sum(len(members[k]) for k in ks)
                    progress.set_running(running)
                except Exception:
                    pass

        th = threading.Thread(target=poll, daemon=True)
        th.start()
        for f, res in as_completed(futures, with_results=True, raise_errors=False):
            if f.status == "error":
                err = f.exception()
                rows = [{"case_key": c.key, "status": "failed", "error": f"lost: the batch's task failed on the cluster: {type(err).__name__}: {err}", "worker": None, "wall_time_s": None} for c in members[f.key]]
            else:
                rows = res
            _record(study, rows, writer, by_key, progress, summary)
            f.release()
    finally:
        stop.set()
        try:
            client.unregister_worker_plugin(plugin_name(study))
        except Exception:
            pass
        client.close()
        if cluster is not None:
            cluster.close()


def _takes_n_workers(client):
    import inspect

    return "n_workers" in inspect.signature(client.scheduler_info).parameters
