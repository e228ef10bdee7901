"""What runs on a Dask worker (or in the client's own process for a serial run).

The archive's bytes travel in :class:`ArchivePlugin`, a ``WorkerPlugin`` registered once
by the client: Dask hands it to every worker, including workers that join (or are
restarted) later, and its ``setup`` writes and extracts the archive into the worker's
local directory once; no shared filesystem is assumed. A task is a batch of cases
(:func:`run_batch`): each runs on the worker's one FMU instance (reset between cases) or,
for rig cases, as one ``hydromuscle-testbed run --jobs 1`` process. A failing case
becomes a row with its error; the instance it broke is replaced for the next case.
"""

import os
import shutil
import tempfile
import threading
import time
import traceback
import zipfile

from distributed.diagnostics.plugin import WorkerPlugin

from .errors import CaseFailure, SweepError
from .fmu_case import FmuSession

#: Extracted archives of this process, by plugin name.
_ARCHIVES = {}
#: FMU instances of this process, by (archive name, thread).
_SESSIONS = {}
_LOCK = threading.Lock()


class Extracted:
    """An archive on this machine: the .fmu file, its extracted folder, its spec."""

    def __init__(self, fmu_path, unzipdir, spec):
        self.fmu_path, self.unzipdir, self.spec = fmu_path, unzipdir, spec


def _safe_extract(data_path, dest):
    with zipfile.ZipFile(data_path) as z:
        for info in z.infolist():
            name = info.filename
            if name.startswith(("/", "\\")) or ".." in name.replace("\\", "/").split("/") or ":" in name:
                raise SweepError(f"archive member {name!r} would be written outside the extraction folder")
        z.extractall(dest)


def install(name, file_name, data, spec, root):
    """Writes the archive's bytes under `root`/`name` and extracts them (once per process
    and archive); returns the :class:`Extracted`."""
    with _LOCK:
        if name in _ARCHIVES:
            return _ARCHIVES[name]
        base = os.path.join(root, "hydromuscle-sweep", name)
        os.makedirs(base, exist_ok=True)
        fmu_path = os.path.join(base, file_name)
        tmp = fmu_path + f".{os.getpid()}.tmp"
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, fmu_path)
        unzipdir = os.path.join(base, "unzipped")
        if not os.path.isdir(unzipdir):
            work = tempfile.mkdtemp(dir=base)
            _safe_extract(fmu_path, work)
            try:
                os.replace(work, unzipdir)
            except OSError:  # another process on this machine was first
                shutil.rmtree(work, ignore_errors=True)
        ext = Extracted(fmu_path, unzipdir, spec)
        _ARCHIVES[name] = ext
        return ext


class ArchivePlugin(WorkerPlugin):
    """Carries one archive to every worker (see module docs)."""

    def __init__(self, name, file_name, data, spec):
        self.name, self.file_name, self.data, self.spec = name, file_name, data, spec

    def setup(self, worker):
        install(self.name, self.file_name, self.data, self.spec, worker.local_directory)

    def teardown(self, worker):
        close_sessions(self.name)


def close_sessions(name=None):
    """Frees this process's FMU instances (of archive `name`, or all)."""
    with _LOCK:
        for k in [k for k in _SESSIONS if name is None or k[0] == name]:
            _SESSIONS.pop(k).close()


def _session(name):
    ext = _ARCHIVES.get(name)
    if ext is None:
        raise SweepError(f"archive {name} was never installed on this worker (the client registers it before submitting)")
    k = (name, threading.get_ident())
    s = _SESSIONS.get(k)
    if s is None:
        s = FmuSession(ext.unzipdir, ext.spec, instance_name=f"sweep-{os.getpid()}")
        _SESSIONS[k] = s
    return s


def _drop_session(name):
    s = _SESSIONS.pop((name, threading.get_ident()), None)
    if s is not None:
        s.close()


def _where():
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"local:{os.getpid()}"


def run_batch(name, kind, cases, settings):
    """Runs `cases` (dicts: key, values, scenario) of archive `name`; returns one result
    dict per case: key, status, error, metrics, wall_time_s, worker (and rig_summary)."""
    out = []
    where = _where()
    for c in cases:
        t0 = time.perf_counter()
        row = {"case_key": c["key"], "worker": where, "status": "ok", "error": None, "metrics": {}}
        try:
            if kind == "fmu":
                s = _session(name)
                row["metrics"] = s.run(c["values"], settings["stop_time"], settings["step"], settings["measure_from"], set(settings["metrics"]), settings["timeout"])
            else:
                from .rig_case import run_rig_case

                row["metrics"], row["rig_summary"] = run_rig_case(_ARCHIVES[name], c, settings)
        except CaseFailure as e:
            row["status"], row["error"] = "failed", str(e)
            if kind == "fmu":
                _drop_session(name)
        except Exception as e:  # anything else: still a row, with where it came from
            tb = traceback.extract_tb(e.__traceback__)[-1]
            row["status"] = "failed"
            row["error"] = f"{type(e).__name__}: {e} ({os.path.basename(tb.filename)}:{tb.lineno})"
            if kind == "fmu":
                _drop_session(name)
        row["wall_time_s"] = time.perf_counter() - t0
        out.append(row)
    return out
