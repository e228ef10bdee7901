"""The result table: one row per case in Parquet (pyarrow), written as batches finish.

A study folder holds ``study.toml`` (a copy of the study file), ``study.json`` (what was
run: archive, token, case count, columns) and the table: ``results.parquet`` plus, while a
study runs, one ``parts/part-*.parquet`` per finished batch (each written to a temporary
name and renamed, so a crash of the client loses at most the batches in flight). At the
end of a run the parts are folded into ``results.parquet``. :func:`read` reads both.

Columns: ``case_key`` (hash of the case: archive token, start values, stop time, step,
window), ``case_index``, ``group``, one column per parameter any group sets (its
effective value in every row), the metric columns, ``status`` ("ok" / "failed"),
``error`` (the failure's text), ``wall_time_s`` (the case on its worker), ``worker``
(address), ``finished_at`` (UTC); rig studies add ``rig_summary`` (the run's summary.json).
"""

import glob
import json
import os
import time
import uuid

import pyarrow as pa
import pyarrow.parquet as pq

from .errors import SweepError
from .metrics import INTEGER_COLUMNS, METRIC_COLUMNS

RESULTS = "results.parquet"
PARTS = "parts"

_FIXED_HEAD = [("case_key", pa.string()), ("case_index", pa.int64()), ("group", pa.string())]
_FIXED_TAIL = [
    ("status", pa.string()),
    ("error", pa.string()),
    ("wall_time_s", pa.float64()),
    ("worker", pa.string()),
    ("finished_at", pa.timestamp("ms", tz="UTC")),
]


def schema_for(study):
    """The table's schema: parameter types from the archive (Real -> float64, Integer ->
    int64, Boolean -> bool), metric columns float64 (counts int64)."""
    fields = list(_FIXED_HEAD)
    for n in study.parameter_columns():
        if n.startswith("scenario."):
            t = pa.int64() if n == "scenario.output_every" else pa.float64()
        else:
            kind = study.archive.variables[n].kind
            t = {"real": pa.float64(), "integer": pa.int64(), "boolean": pa.bool_()}[kind]
        fields.append((n, t))
    for m in study.metrics:
        for col in METRIC_COLUMNS[m]:
            fields.append((col, pa.int64() if col in INTEGER_COLUMNS else pa.float64()))
    if study.kind == "rig":
        fields.append(("rig_summary", pa.string()))  # the run folder's summary.json
    fields += _FIXED_TAIL
    return pa.schema(fields)


def metric_columns(study):
    """The metric columns of `study`, in table order."""
    return [c for m in study.metrics for c in METRIC_COLUMNS[m]]


class Writer:
    """Appends finished rows to a study folder as Parquet parts."""

    def __init__(self, out, study):
        self.out = out
        self.schema = schema_for(study)
        os.makedirs(os.path.join(out, PARTS), exist_ok=True)

    def write(self, rows):
        """Writes `rows` (dicts by column) as one part, atomically."""
        if not rows:
            return
        cols = {f.name: [r.get(f.name) for r in rows] for f in self.schema}
        table = pa.table(cols, schema=self.schema)
        name = f"part-{time.time_ns():020d}-{uuid.uuid4().hex[:8]}.parquet"
        tmp = os.path.join(self.out, PARTS, "." + name + ".tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, os.path.join(self.out, PARTS, name))

    def compact(self):
        """Folds every part into results.parquet (atomic replace) and removes them."""
        parts = sorted(glob.glob(os.path.join(self.out, PARTS, "part-*.parquet")))
        table = read(self.out, schema=self.schema)
        if table is None:
            return
        tmp = os.path.join(self.out, "." + RESULTS + ".tmp")
        pq.write_table(table, tmp)
        os.replace(tmp, os.path.join(self.out, RESULTS))
        for p in parts:
            os.remove(p)


def read(out, schema=None):
    """The table of a study folder (results.parquet and any parts), one row per case key
    (the latest where a case was rerun), sorted by case index; None when empty."""
    files = []
    if os.path.isfile(os.path.join(out, RESULTS)):
        files.append(os.path.join(out, RESULTS))
    files += sorted(glob.glob(os.path.join(out, PARTS, "part-*.parquet")))
    if not files:
        return None
    tables = []
    for f in files:
        try:
            t = pq.read_table(f)
        except Exception as e:
            raise SweepError(f"{f}: not a readable Parquet file ({e}); move it away to go on") from None
        if schema is not None:
            t = _conform(t, schema, f)
        tables.append(t)
    table = pa.concat_tables(tables, promote_options="default")
    keys = table.column("case_key").to_pylist()
    last = {k: i for i, k in enumerate(keys)}
    keep = sorted(last.values(), key=lambda i: table.column("case_index")[i].as_py())
    return table.take(keep)


def _conform(t, schema, f):
    cols = []
    for field in schema:
        if field.name in t.column_names:
            try:
                cols.append(t.column(field.name).cast(field.type))
            except pa.ArrowInvalid as e:
                raise SweepError(f"{f}: column {field.name} does not fit this study ({e})") from None
        else:
            cols.append(pa.nulls(len(t), field.type))
    return pa.table(cols, schema=schema)


def write_meta(out, study, n_cases):
    """study.toml and study.json of the folder."""
    with open(os.path.join(out, "study.toml"), "w") as f:
        f.write(study.text)
    meta = {
        "name": study.name,
        "description": study.description,
        "kind": study.kind,
        "study_file": study.path,
        "archive": study.archive.path,
        "archive_sha256": study.archive.sha256,
        "instantiation_token": study.archive.token,
        "fmi_version": study.archive.fmi_version,
        "stop_time": study.stop_time,
        "step": study.step,
        "measure_from": study.measure_from,
        "metrics": study.metrics,
        "parameters": study.parameter_columns(),
        "groups": [g.name for g in study.groups],
        "cases": n_cases,
    }
    with open(os.path.join(out, "study.json"), "w") as f:
        json.dump(meta, f, indent=2)


def read_meta(out):
    """study.json of a study folder."""
    p = os.path.join(out, "study.json")
    try:
        with open(p) as f:
            return json.load(f)
    except OSError:
        raise SweepError(f"{out}: no study.json: not a study folder (hydromuscle-sweep run ... --out {out})") from None
