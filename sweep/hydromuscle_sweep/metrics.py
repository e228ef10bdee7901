"""The derived metrics of a case, each computed from the FMU's outputs (or the rig's
time series) over the measured window ``(measure_from, stop]``. Definitions (also in
docs/architecture.md, "Design studies"):

- ``efficiency``: total efficiency Eq 2.16 / 100 = W_mech,out / E_fluid,in,S over the
  window, both the FMU's accumulators (``energy.positive_work``: Eq 2.19, positive
  mechanical work only; ``energy.supply``: Eq 2.20, fluid energy taken from the rail)
  read at the window's ends; ``positive_work_j`` and ``supply_energy_j`` are the two.
- ``rms_error_deg``: RMS of ``reference.angle - arm.angle`` over the window's samples, deg.
- ``shifts_per_cycle``: recruitment shifts (``recruitment.shift_count`` increments, up
  and down) in the window over the number of reference cycles in it (sine reference);
  ``shifts`` is the count itself.
- ``peak_unit_pressure_pa``: highest ``unit[i].pressure`` of any motor unit in the
  window, Pa gauge.
- ``upshift_lag_s``: mean time from an upshift in the window until every fiber of each
  recruited unit is taut (``fiber[j].slack`` false), the lag of sec 2.6.1 ("needs to fill
  up with oil before it begins contributing"); upshifts whose unit is derecruited first
  count in ``unfinished_upshifts``; empty (null) when no upshift completed.
- ``settle_time_s``: sine reference: time after the start-up ramp until the arm's angle
  stays within 5 % of the reference's peak-to-peak of its last cycle's periodic path
  (|theta(t) - theta(t + m T)| with t + m T in the last cycle), i.e. until steady cyclic
  tracking is reached (sec 2.6.1: "usually after about one to two full cycles"); smooth
  step (Eq 3.9): Table 3.2's 5 % settling time from the reference's 50 % crossing
  (``hydromuscle-signal``'s ``settling_time_5pct``); null otherwise or when the run is
  shorter than two cycles.

Every metric of an FMU case is also integrated by the FMU itself over the window
``metrics.window_start``/``metrics.window_end`` (its ``metrics.*`` outputs, sampled after
every controller period); :func:`from_window` turns those outputs into the same columns,
so a case needs a few long ``doStep`` calls instead of one per 1 ms step.
"""

import math
from dataclasses import dataclass

import numpy as np

from .errors import CaseFailure

#: Metric names a study may ask for, and the columns each adds to the result table.
METRIC_COLUMNS = {
    "efficiency": ("efficiency", "positive_work_j", "supply_energy_j"),
    "rms_error_deg": ("rms_error_deg",),
    "shifts_per_cycle": ("shifts_per_cycle", "shifts"),
    "peak_unit_pressure": ("peak_unit_pressure_pa",),
    "upshift_lag": ("upshift_lag_s", "unfinished_upshifts"),
    "settle_time": ("settle_time_s",),
}

#: Integer-valued metric columns (the rest are float64).
INTEGER_COLUMNS = {"shifts", "unfinished_upshifts"}

#: Settling band of `settle_time_s`, fraction (Table 3.2's 5 %).
SETTLE_BAND = 0.05


@dataclass
class Reference:
    """What the metrics need to know of the reference: ``mode`` (the FMU's
    ``reference.mode``: 1 sine, 2 smooth step), the sine's frequency (Hz) and amplitude
    (rad), the start-up ramp (s)."""

    mode: int
    frequency: float = 0.0
    amplitude: float = 0.0
    startup_ramp: float = 0.0


@dataclass
class Trace:
    """Samples of one case after each communication step (times ``t``, s)."""

    t: np.ndarray
    reference: np.ndarray  # rad
    angle: np.ndarray  # rad
    level: np.ndarray  # recruitment level, int
    pressures: np.ndarray  # (samples, units in use), Pa
    slack: np.ndarray | None  # (samples, fibers in use), bool
    fibers_per_unit: int
    shift_count: np.ndarray | None = None  # cumulative shifts; None: from level changes


def check_finite(name, values, t):
    """Raises :class:`CaseFailure` naming `name` and the first time it is NaN or Inf."""
    bad = ~np.isfinite(values)
    if bad.any():
        k = int(np.argmax(bad.reshape(len(t), -1).any(axis=1))) if values.ndim > 1 else int(np.argmax(bad))
        raise CaseFailure(f"{name} is {values.reshape(len(t), -1)[k].tolist()} (not finite) at t = {t[k]:.6g} s")


def _window(tr, measure_from):
    return tr.t > measure_from + 1e-12


def efficiency(work, energy):
    """Eq 2.16 / 100 from the window's positive work and supply energy (J); 0 when no
    fluid energy was taken."""
    return work / energy if energy > 0.0 else 0.0


def upshift_lag(tr, w):
    """(mean lag s or None, unfinished upshifts) over the window `w` (bool mask)."""
    if tr.slack is None:
        return None, 0
    k = tr.fibers_per_unit
    idx = np.flatnonzero(w)
    pending = []  # (upshift time, unit index)
    lags, unfinished = [], 0
    for n, i in enumerate(idx):
        if n > 0 and tr.level[i] != tr.level[idx[n - 1]]:
            before, after = int(tr.level[idx[n - 1]]), int(tr.level[i])
            if after > before:
                pending.extend((tr.t[i], u) for u in range(before, after))
            else:
                keep = [(t0, u) for (t0, u) in pending if u < after]
                unfinished += len(pending) - len(keep)
                pending = keep
        still = []
        for t0, u in pending:
            if not tr.slack[i, u * k : (u + 1) * k].any():
                lags.append(tr.t[i] - t0)
            else:
                still.append((t0, u))
        pending = still
    return (float(np.mean(lags)) if lags else None), unfinished


def settle_time(tr, ref, stop):
    """`settle_time_s` (module docs), or None where it is not defined."""
    if ref.mode == 1 and ref.frequency > 0.0:
        period = 1.0 / ref.frequency
        h = float(tr.t[1] - tr.t[0]) if len(tr.t) > 1 else 0.0
        if h <= 0.0:
            return None
        n_period = period / h
        if abs(n_period - round(n_period)) > 1e-6 or stop - ref.startup_ramp < 2.0 * period - 1e-9:
            return None
        n_period = int(round(n_period))
        last = len(tr.t) - n_period  # first sample of the last cycle
        first = int(np.searchsorted(tr.t, ref.startup_ramp - 1e-12))
        if last - first < n_period:
            return None
        k = np.arange(first, last)
        j = last + (k - last) % n_period
        dev = np.abs(tr.angle[k] - tr.angle[j])
        out = np.flatnonzero(dev > SETTLE_BAND * 2.0 * abs(ref.amplitude))
        return 0.0 if len(out) == 0 else float(tr.t[k[out[-1]]] - ref.startup_ramp + h)
    if ref.mode == 2:
        r = tr.reference
        r0, r1 = r[0], r[-1]
        height = r1 - r0
        if abs(height) < 1e-12:
            return None
        half = r0 + 0.5 * height
        crossed = np.flatnonzero((r - half) * np.sign(height) >= 0.0)
        if len(crossed) == 0:
            return None
        event = crossed[0]
        out = np.flatnonzero(np.abs(tr.angle[event:] - r1) > SETTLE_BAND * abs(height))
        if len(out) == 0:
            return 0.0
        if event + out[-1] == len(r) - 1:
            return None  # never settled within the run
        return float(tr.t[event + out[-1] + 1] - tr.t[event])
    return None


def compute(tr, ref, measure_from, stop, work, energy, wanted):
    """The metric columns of `wanted` (names of :data:`METRIC_COLUMNS`) for one case;
    `work` and `energy` are the window's positive work and supply energy (J)."""
    for name, v in (("reference.angle", tr.reference), ("arm.angle", tr.angle), ("unit pressures", tr.pressures)):
        check_finite(name, v, tr.t)
    if not (math.isfinite(work) and math.isfinite(energy)):
        raise CaseFailure(f"energy accumulators not finite: positive work {work} J, supply energy {energy} J")
    w = _window(tr, measure_from)
    if not w.any():
        raise CaseFailure(f"no samples after measure_from = {measure_from} s (stop {stop} s)")
    out = {}
    if "efficiency" in wanted:
        out.update(efficiency=efficiency(work, energy), positive_work_j=float(work), supply_energy_j=float(energy))
    if "rms_error_deg" in wanted:
        e = tr.reference[w] - tr.angle[w]
        out["rms_error_deg"] = math.degrees(math.sqrt(float(np.mean(e * e))))
    if "shifts_per_cycle" in wanted:
        i0 = int(np.argmax(w)) - 1
        if tr.shift_count is not None:
            base = tr.shift_count[i0] if i0 >= 0 else 0
            shifts = int(tr.shift_count[-1] - base)
        else:
            lv = tr.level[max(i0, 0) :]
            shifts = int(np.count_nonzero(np.diff(lv)))
        cycles = (stop - measure_from) * ref.frequency if ref.mode == 1 else 0.0
        out["shifts"] = shifts
        out["shifts_per_cycle"] = shifts / cycles if cycles > 0 else None
    if "peak_unit_pressure" in wanted:
        out["peak_unit_pressure_pa"] = float(np.max(tr.pressures[w])) if tr.pressures.size else None
    if "upshift_lag" in wanted:
        lag, unfinished = upshift_lag(tr, w)
        out["upshift_lag_s"] = lag
        out["unfinished_upshifts"] = unfinished
    if "settle_time" in wanted:
        out["settle_time_s"] = settle_time(tr, ref, stop)
    return out


#: The FMU's window outputs (``metrics.*``) :func:`from_window` reads.
WINDOW_OUTPUTS = (
    "metrics.samples",
    "metrics.positive_work",
    "metrics.supply_energy",
    "metrics.rms_error",
    "metrics.shifts",
    "metrics.peak_unit_pressure",
    "metrics.upshift_lag",
    "metrics.upshifts",
    "metrics.unfinished_upshifts",
    "metrics.settle_time",
)


def from_window(values, ref, measure_from, stop, wanted):
    """The metric columns of `wanted` from the FMU's window outputs `values` (a dict of
    :data:`WINDOW_OUTPUTS`, the window ``(measure_from, stop]``): the definitions of
    :func:`compute`, integrated by the FMU over the same samples."""
    bad = {k: v for k, v in values.items() if not math.isfinite(v)}
    if bad:
        raise CaseFailure(f"window metrics not finite: {bad}")
    if values["metrics.samples"] < 1:
        raise CaseFailure(f"no samples after measure_from = {measure_from} s (stop {stop} s)")
    work, energy = values["metrics.positive_work"], values["metrics.supply_energy"]
    out = {}
    if "efficiency" in wanted:
        out.update(efficiency=efficiency(work, energy), positive_work_j=float(work), supply_energy_j=float(energy))
    if "rms_error_deg" in wanted:
        out["rms_error_deg"] = math.degrees(values["metrics.rms_error"])
    if "shifts_per_cycle" in wanted:
        shifts = int(values["metrics.shifts"])
        cycles = (stop - measure_from) * ref.frequency if ref.mode == 1 else 0.0
        out["shifts"] = shifts
        out["shifts_per_cycle"] = shifts / cycles if cycles > 0 else None
    if "peak_unit_pressure" in wanted:
        out["peak_unit_pressure_pa"] = float(values["metrics.peak_unit_pressure"])
    if "upshift_lag" in wanted:
        done = int(values["metrics.upshifts"])
        out["upshift_lag_s"] = float(values["metrics.upshift_lag"]) if done > 0 else None
        out["unfinished_upshifts"] = int(values["metrics.unfinished_upshifts"])
    if "settle_time" in wanted:
        st = float(values["metrics.settle_time"])
        out["settle_time_s"] = st if st >= 0.0 else None
    return out
