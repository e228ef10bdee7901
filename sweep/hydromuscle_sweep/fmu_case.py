"""FMU cases: one fmpy co-simulation instance of an extracted archive, reused for every
case of a worker (``reset`` between cases, as fmpy's efficient loops do), stepping the
built-in arm (or whatever the start values configure) to the stop time.

Two ways to a case's metrics, the same numbers (tests/sweep/test_window_metrics.py):

- integrated (the default, where the archive has the ``metrics.*`` window and the study
  steps at the controller period): the FMU integrates every metric over the window
  ``(measure_from, stop]`` and runs long communication steps as whole 1 ms internal
  steps, bit for bit its 1 ms steps; the case is a few ``doStep`` calls of
  :data:`CHUNK` s and one read of the window outputs;
- per step (``per_step=True``, or an archive without the window): one ``doStep`` per
  study step, recording what the metrics need through preallocated ctypes arrays, for
  cases that need the time series.

Works on FMI 2.0 (``FMU2Slave``) and FMI 3.0 (``FMU3Slave``) archives. Messages the FMU
logs with status error or fatal are kept and become the case's error text.
"""

import time
from ctypes import byref

import numpy as np
from fmpy.fmi1 import FMICallException

from . import metrics
from .errors import CaseFailure

#: Wall-clock checks of the case timeout every this many steps.
_CHECK_EVERY = 500

#: Communication step of the integrated path, s (the timeout is checked between steps).
CHUNK = 1.0


class _Log:
    """The FMU's error messages of the current call sequence."""

    def __init__(self):
        self.messages = []

    def add(self, status, message):
        if status >= 3:  # error, fatal
            self.messages.append(message)

    def take(self):
        m, self.messages = self.messages, []
        return "; ".join(m)


class FmuSession:
    """One instance of the archive extracted in `unzipdir` (identity from `spec`: a dict
    with major, model_identifier, token, variables {name: (vr, kind)})."""

    def __init__(self, unzipdir, spec, instance_name="sweep"):
        self.spec = spec
        self.vars = spec["variables"]
        self.major = spec["major"]
        self.log = _Log()
        if self.major == 2:
            from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, calloc, free
            from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE

            self.fmu = FMU2Slave(guid=spec["token"], unzipDirectory=unzipdir, modelIdentifier=spec["model_identifier"], instanceName=instance_name)
            cb = fmi2CallbackFunctions()
            cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: self.log.add(status, msg.decode("utf-8", "replace")))
            cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
            cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
            try:
                from fmpy.logging import addLoggerProxy

                addLoggerProxy(byref(cb))  # formats the FMU's variadic message
            except Exception:  # without the proxy the message is the format string
                pass
            self._callbacks = cb
            self.fmu.instantiate(callbacks=cb)
        else:
            from fmpy.fmi3 import FMU3Slave

            self.fmu = FMU3Slave(guid=spec["token"], unzipDirectory=unzipdir, modelIdentifier=spec["model_identifier"], instanceName=instance_name)
            self.fmu.instantiate(logMessage=lambda env, status, cat, msg: self.log.add(status, msg.decode("utf-8", "replace")))
        self.fresh = True

    def close(self):
        """Frees the instance and unloads the library."""
        try:
            self.fmu.terminate()
        except Exception:
            pass
        try:
            self.fmu.freeInstance()
        except Exception:
            pass

    # --- value access -------------------------------------------------------------

    def _vr(self, name):
        try:
            return self.vars[name]
        except KeyError:
            raise CaseFailure(f"the archive has no variable {name!r}") from None

    def _set(self, values):
        groups = {"real": ([], []), "integer": ([], []), "boolean": ([], [])}
        for name, value in values.items():
            vr, kind = self._vr(name)
            groups[kind][0].append(vr)
            groups[kind][1].append(value)
        f = self.fmu
        for kind, (vrs, vals) in groups.items():
            if not vrs:
                continue
            if kind == "real":
                (f.setReal if self.major == 2 else f.setFloat64)(vrs, [float(v) for v in vals])
            elif kind == "integer":
                (f.setInteger if self.major == 2 else f.setInt32)(vrs, [int(v) for v in vals])
            else:
                f.setBoolean(vrs, [bool(v) for v in vals])

    def _call(self, what, fn, *args):
        try:
            return fn(*args)
        except FMICallException as e:
            msg = self.log.take() or str(e)
            raise CaseFailure(f"{what}: {msg}") from None

    def initialise(self, values, stop):
        """Reset (unless fresh), set the start values, initialise; errors name what the
        FMU said."""
        f = self.fmu
        self.log.take()
        if not self.fresh:
            self._call("fmiReset", f.reset)
        self.fresh = False
        if self.major == 2:
            self._call("fmi2SetupExperiment", f.setupExperiment, None, 0.0, stop)
            self._call("setting the start values", self._set, values)
            self._call("fmi2EnterInitializationMode", f.enterInitializationMode)
            self._call("fmi2ExitInitializationMode", f.exitInitializationMode)
        else:
            self._call("setting the start values", self._set, values)
            self._call("fmi3EnterInitializationMode", f.enterInitializationMode, None, 0.0, stop)
            self._call("fmi3ExitInitializationMode", f.exitInitializationMode)

    def get(self, name):
        """One value by name (after initialisation)."""
        vr, kind = self._vr(name)
        f = self.fmu
        if kind == "real":
            return (f.getReal if self.major == 2 else f.getFloat64)([vr])[0]
        if kind == "integer":
            return (f.getInteger if self.major == 2 else f.getInt32)([vr])[0]
        return bool(f.getBoolean([vr])[0])

    # --- one case -----------------------------------------------------------------

    def run(self, values, stop, step, measure_from, wanted, timeout, per_step=False):
        """Runs one case (start `values`, 0..`stop` at `step`) and returns its metrics
        (module docs: integrated unless `per_step`)."""
        started = time.perf_counter()
        n = int(round(stop / step))
        if n < 1 or abs(n * step - stop) > 1e-9 * max(1.0, stop):
            raise CaseFailure(f"stop_time {stop} s is not a whole number of steps of {step} s")
        windowed = not per_step and "metrics.window_end" in self.vars and stop > measure_from
        if windowed:
            values = dict(values, **{"metrics.window_start": max(measure_from, 0.0), "metrics.window_end": stop})
        self.initialise(values, stop)
        ref = metrics.Reference(
            mode=int(self.get("reference.mode")),
            frequency=float(self.get("reference.sine.frequency")),
            amplitude=float(self.get("reference.sine.amplitude")),
            startup_ramp=float(self.get("reference.startup_ramp")),
        )
        if windowed and abs(float(self.get("controller.period")) - step) <= 1e-12:
            return self._run_integrated(n, step, ref, measure_from, stop, wanted, started, timeout)
        return self._run_per_step(n, step, ref, measure_from, stop, wanted, started, timeout)

    def _do_step(self, t, h):
        try:
            self.fmu.doStep(t, h)
        except FMICallException:
            raise CaseFailure(f"doStep at t = {t:.6g} s: {self.log.take() or 'the FMU returned an error'}") from None

    def _run_integrated(self, n, step, ref, measure_from, stop, wanted, started, timeout):
        """The case in steps of :data:`CHUNK` (whole study steps), then the window outputs."""
        per = max(1, int(round(CHUNK / step)))
        j = 0
        while j < n:
            k = min(per, n - j)
            self._do_step(j * step, k * step)
            j += k
            if time.perf_counter() - started > timeout:
                raise CaseFailure(f"timeout: {timeout} s of wall time exceeded at t = {j * step:.6g} of {stop} s")
        values = {x: self.get(x) for x in metrics.WINDOW_OUTPUTS}
        return metrics.from_window(values, ref, measure_from, stop, wanted)

    def _run_per_step(self, n, step, ref, measure_from, stop, wanted, started, timeout):
        """The case one ``doStep`` per study step, sampling the trace the metrics need."""
        units = int(self.get("bundle.units"))
        k = int(self.get("bundle.fibers_per_unit"))
        if int(self.get("recruitment.mode")) == 0:  # the SEM: every fiber on one valve
            units, k = 1, units * k
        m = int(round(measure_from / step))
        rnames = ["reference.angle", "arm.angle"] + [f"unit[{u + 1}].pressure" for u in range(units)]
        inames = ["recruitment.level", "recruitment.shift_count"]
        bnames = [f"fiber[{i + 1}].slack" for i in range(units * k)] if "upshift_lag" in wanted else []
        reals = np.empty((n, len(rnames)))
        ints = np.empty((n, 2), dtype=np.int64)
        slack = np.empty((n, len(bnames)), dtype=bool) if bnames else None
        energy_names = ["energy.positive_work", "energy.supply"]
        f = self.fmu
        if self.major == 2:
            from fmpy.fmi2 import fmi2Boolean, fmi2Integer, fmi2Real, fmi2True, fmi2ValueReference

            c = f.component
            do_step = f.fmi2DoStep
            get_r, get_i, get_b = f.fmi2GetReal, f.fmi2GetInteger, f.fmi2GetBoolean
            rv = (fmi2ValueReference * len(rnames))(*[self._vr(x)[0] for x in rnames])
            iv = (fmi2ValueReference * 2)(*[self._vr(x)[0] for x in inames])
            bv = (fmi2ValueReference * max(1, len(bnames)))(*[self._vr(x)[0] for x in bnames])
            rbuf, ibuf, bbuf = (fmi2Real * len(rnames))(), (fmi2Integer * 2)(), (fmi2Boolean * max(1, len(bnames)))()
            nr, nb = len(rnames), len(bnames)

            def advance(t):
                do_step(c, t, step, fmi2True)

            def sample(j):
                get_r(c, rv, nr, rbuf)
                get_i(c, iv, 2, ibuf)
                reals[j] = rbuf
                ints[j] = ibuf
                if nb:
                    get_b(c, bv, nb, bbuf)
                    slack[j] = bbuf
        else:
            from fmpy.fmi3 import fmi3Boolean, fmi3Float64, fmi3Int32, fmi3ValueReference

            c = f.component
            do_step = f.fmi3DoStep
            get_r, get_i, get_b = f.fmi3GetFloat64, f.fmi3GetInt32, f.fmi3GetBoolean
            rv = (fmi3ValueReference * len(rnames))(*[self._vr(x)[0] for x in rnames])
            iv = (fmi3ValueReference * 2)(*[self._vr(x)[0] for x in inames])
            bv = (fmi3ValueReference * max(1, len(bnames)))(*[self._vr(x)[0] for x in bnames])
            rbuf, ibuf, bbuf = (fmi3Float64 * len(rnames))(), (fmi3Int32 * 2)(), (fmi3Boolean * max(1, len(bnames)))()
            nr, nb = len(rnames), len(bnames)
            ev, term, early, last = fmi3Boolean(), fmi3Boolean(), fmi3Boolean(), fmi3Float64()
            refs = (byref(ev), byref(term), byref(early), byref(last))

            def advance(t):
                do_step(c, t, step, fmi3Boolean(True), *refs)

            def sample(j):
                get_r(c, rv, nr, rbuf, nr)
                get_i(c, iv, 2, ibuf, 2)
                reals[j] = rbuf
                ints[j] = ibuf
                if nb:
                    get_b(c, bv, nb, bbuf, nb)
                    slack[j] = bbuf

        w0 = e0 = 0.0
        t = 0.0
        for j in range(n):
            try:
                advance(t)
            except FMICallException:
                raise CaseFailure(f"doStep at t = {t:.6g} s: {self.log.take() or 'the FMU returned an error'}") from None
            t = (j + 1) * step
            sample(j)
            if j + 1 == m:
                w0, e0 = (self.get(x) for x in energy_names)
            if (j + 1) % _CHECK_EVERY == 0 and time.perf_counter() - started > timeout:
                raise CaseFailure(f"timeout: {timeout} s of wall time exceeded at t = {t:.6g} of {stop} s")
        w1, e1 = (self.get(x) for x in energy_names)
        tr = metrics.Trace(
            t=np.arange(1, n + 1) * step,
            reference=reals[:, 0],
            angle=reals[:, 1],
            level=ints[:, 0],
            pressures=reals[:, 2:],
            slack=slack,
            fibers_per_unit=k,
            shift_count=ints[:, 1],
        )
        return metrics.compute(tr, ref, measure_from, stop, w1 - w0, e1 - e0, wanted)


def spec_of(archive):
    """What a worker needs of an :class:`~hydromuscle_sweep.archive.Archive` to run it
    (plain data: pickles small)."""
    return {
        "major": archive.major,
        "model_identifier": archive.model_identifier,
        "token": archive.token,
        "variables": {v.name: (v.value_reference, v.kind) for v in archive.variables.values() if v.kind in ("real", "integer", "boolean")},
    }

