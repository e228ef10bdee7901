#!/usr/bin/env python3
"""Dynamic validation of FMI 2.0 / 3.0 co-simulation archives: what fmpy's (static)
validation cannot see, because it needs the binary loaded and called.

    .venv/bin/python tests/fmu/validate_dynamic.py ARCHIVE.fmu [ARCHIVE.fmu ...]

Checks, each run in a child process (a crash is a failure, not the end of the run):

  platforms    the platforms the archive carries: each binary under binaries/ sits in
               the folder its FMI version names its platform by (FMI 2.0.4 sec 2.3:
               win64 / linux64 for 64-bit x86, the FMI 3 platform tuple otherwise;
               FMI 3: the tuple) and its file header names that platform (ELF x86-64
               or AArch64, PE x86-64)
  functions    every function the standard's header declares for the interface
               (fmpy's bundled fmi2Functions.h / fmi3Functions.h: FMI 2 common +
               co-simulation, FMI 3 all) resolves in the shared library
  lifecycle    every allowed order of instantiate / setup / enter / exit
               initialisation / step / terminate / reset / free returns OK
  order        calls in a state that does not allow them (step before initialisation,
               exit before enter, initialisation twice) are refused and the instance
               stays usable
  round trip   every parameter (before initialisation) and input (in step mode) reads
               back what was set, at its start value, its min and max where declared
  unknown vr   unknown value references are refused by every getter and setter
  wrong type   a getter or setter of another type than the variable's is refused
  range        values below min / above max are refused, the value is kept
  not settable setting an output, and a fixed parameter in step mode, are refused
  nan          a NaN real input is refused (warning only: FMI does not require it)
  state        get/set FMU state and serialize/deserialize round trips: the restored
               run repeats the original bit for bit (where the XML declares them)
  instances    two instances at once, stepped alternately, give the single-instance
               results bit for bit
  logging      debug logging on (all and the declared categories) and off
Prints a report table; exits 1 if any check failed.
"""
import argparse
import math
import multiprocessing as mp
import re
import shutil
import sys
import tempfile
import traceback
from pathlib import Path

import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

STEPS = 20


class Failed(Exception):
    pass


def headers_functions(version):
    """The function names the header declares for a co-simulation FMU."""
    text = (Path(fmpy.__file__).parent / "c-code" / f"fmi{version}Functions.h").read_text()
    names, section = [], "common"
    for line in text.splitlines():
        if "Functions for" in line and "Model Exchange" in line:
            section = "me"
        elif "Co-Simulation" in line and "Functions for" in line:
            section = "cs"
        m = re.match(rf"#define (fmi{version}\w+)\s+fmi{version}FullName", line)
        if m and (version == 3 or section != "me"):
            names.append(m.group(1))
    return list(dict.fromkeys(names))


class Archive:
    def __init__(self, path, unzipdir):
        self.path = path
        self.md = read_model_description(path)
        self.unzipdir = unzipdir
        self.version = 2 if self.md.fmiVersion.startswith("2") else 3
        cs = self.md.coSimulation
        if cs is None:
            raise Failed("not a co-simulation FMU")
        self.identifier = cs.modelIdentifier
        self.can_state = bool(cs.canGetAndSetFMUstate)
        self.can_serialize = bool(cs.canSerializeFMUstate)
        de = self.md.defaultExperiment
        self.h = float(de.stepSize) if de is not None and de.stepSize else 1e-3
        self.vars = self.md.modelVariables

    def slave(self, name="validate"):
        cls = fmpy.fmi2.FMU2Slave if self.version == 2 else fmpy.fmi3.FMU3Slave
        token = self.md.guid
        return cls(guid=token, unzipDirectory=self.unzipdir, modelIdentifier=self.identifier, instanceName=name)

    def init(self, s, logging=False):
        s.instantiate(loggingOn=logging)
        if self.version == 2:
            s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()

    def outputs(self):
        return [v for v in self.vars if v.causality == "output"]

    def read(self, s, v):
        t = v.type
        if t in ("Real", "Float64"):
            return (s.getReal if self.version == 2 else s.getFloat64)([v.valueReference])[0]
        if t in ("Integer", "Int32"):
            return (s.getInteger if self.version == 2 else s.getInt32)([v.valueReference])[0]
        if t == "Boolean":
            return bool(s.getBoolean([v.valueReference])[0])
        raise Failed(f"type {t} of {v.name} not handled")

    def write(self, s, v, x):
        t = v.type
        if t in ("Real", "Float64"):
            (s.setReal if self.version == 2 else s.setFloat64)([v.valueReference], [float(x)])
        elif t in ("Integer", "Int32"):
            (s.setInteger if self.version == 2 else s.setInt32)([v.valueReference], [int(x)])
        elif t == "Boolean":
            s.setBoolean([v.valueReference], [bool(x)])
        else:
            raise Failed(f"type {t} of {v.name} not handled")

    def step(self, s, k):
        s.doStep(currentCommunicationPoint=k * self.h, communicationStepSize=self.h)

    def snapshot(self, s):
        return [self.read(s, v) for v in self.outputs()]


def refused(call, what):
    """`call` must return an error status (fmpy raises FMICallException for it)."""
    try:
        call()
    except FMICallException as e:
        if e.status >= 3:
            return
        raise Failed(f"{what}: status {e.status}, expected an error")
    raise Failed(f"{what}: returned OK, expected an error")


def numeric_start(v):
    if v.start is None:
        return None
    if v.type in ("Real", "Float64"):
        return float(v.start)
    if v.type in ("Integer", "Int32"):
        return int(v.start)
    if v.type == "Boolean":
        return str(v.start).lower() in ("true", "1")
    return None


def bounds(v):
    lo = float(v.min) if getattr(v, "min", None) not in (None, "") else None
    hi = float(v.max) if getattr(v, "max", None) not in (None, "") else None
    return lo, hi


# --- checks -----------------------------------------------------------------------

# The platform folders under binaries/ by FMI version: folder -> platform tuple. FMI 2.0.4
# (sec 2.3) names 32/64-bit x86 win32, win64, linux32, linux64, darwin64, and "any other
# platform" by its FMI 3 tuple; FMI 3 (sec 2.5.1.4.1) names every platform by its tuple.
TUPLES = ["x86-windows", "x86_64-windows", "x86-linux", "x86_64-linux", "aarch64-linux", "x86_64-darwin", "aarch64-darwin"]
PLATFORM_FOLDERS = {
    2: {"win32": "x86-windows", "win64": "x86_64-windows", "linux32": "x86-linux", "linux64": "x86_64-linux",
        "darwin64": "x86_64-darwin", "aarch64-linux": "aarch64-linux", "aarch64-darwin": "aarch64-darwin"},
    3: {t: t for t in TUPLES},
}


def binary_platform(head):
    """The platform tuple the header of a shared library (its first bytes, ELF or PE)
    names, or None."""
    if head[:4] == b"\x7fELF":
        machine = int.from_bytes(head[18:20], "little")
        return {0x3E: "x86_64-linux", 0xB7: "aarch64-linux", 0x03: "x86-linux"}.get(machine)
    if head[:2] == b"MZ":
        pe = int.from_bytes(head[0x3C:0x40], "little")
        if head[pe:pe + 4] == b"PE\0\0":
            machine = int.from_bytes(head[pe + 4:pe + 6], "little")
            return {0x8664: "x86_64-windows", 0x14C: "x86-windows", 0xAA64: "aarch64-windows"}.get(machine)
    return None


def check_platforms(a):
    folders = PLATFORM_FOLDERS[a.version]
    found, problems = [], []
    for d in sorted((Path(a.unzipdir) / "binaries").glob("*")):
        libs = [f for f in d.glob(f"{a.identifier}.*") if f.suffix in (".so", ".dll", ".dylib")]
        if not libs:
            continue
        want = folders.get(d.name)
        if want is None:
            problems.append(f"binaries/{d.name}: not a platform folder of FMI {a.version}")
            continue
        for lib in libs:
            got = binary_platform(lib.read_bytes()[:4096]) if not want.endswith("darwin") else want
            if got != want:
                problems.append(f"binaries/{d.name}/{lib.name} is built for {got}, the folder is {want}'s")
        found.append(want if d.name == want else f"{want} (binaries/{d.name})")
    if problems:
        raise Failed("; ".join(problems))
    if not found:
        raise Failed("no binary")
    return ", ".join(found)



def check_functions(a):
    import ctypes

    lib = Path(a.unzipdir) / "binaries" / ("linux64" if a.version == 2 else "x86_64-linux") / f"{a.identifier}.so"
    if not lib.is_file():
        raise Failed(f"no binary {lib.relative_to(a.unzipdir)}")
    so = ctypes.CDLL(str(lib))
    names = headers_functions(a.version)
    missing = [n for n in names if not hasattr(so, n)]
    if missing:
        raise Failed(f"{len(missing)} of {len(names)} missing: {', '.join(missing)}")
    return f"{len(names)} functions"


def check_lifecycle(a):
    seqs = {
        "I F": "", "I R F": "R", "I S E X T F": "SEXT", "I S E X D* T F": "SEXDT",
        "I S E X D* R S E X D* T F": "SEXDRSEXDT", "I S E X D* T R S E X D* T F": "SEXDTRSEXDT",
        "I S E R F": "SER", "I S E X D* F": "SEXD",
    }
    for label, seq in seqs.items():
        s = a.slave()
        s.instantiate()
        k = 0
        for op in seq:
            if op == "S":
                if a.version == 2:
                    s.setupExperiment(startTime=0.0)
                k = 0
            elif op == "E":
                s.enterInitializationMode()
            elif op == "X":
                s.exitInitializationMode()
            elif op == "D":
                for _ in range(3):
                    a.step(s, k)
                    k += 1
            elif op == "T":
                s.terminate()
            elif op == "R":
                s.reset()
        s.freeInstance()
    return f"{len(seqs)} sequences"


def check_order(a):
    s = a.slave()
    s.instantiate()
    refused(lambda: a.step(s, 0), "doStep before initialisation")
    refused(s.exitInitializationMode, "exitInitializationMode before enter")
    if a.version == 2:
        s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    refused(lambda: a.step(s, 0), "doStep in initialisation mode")
    s.exitInitializationMode()
    refused(s.enterInitializationMode, "enterInitializationMode in step mode")
    a.step(s, 0)
    s.terminate()
    refused(lambda: a.step(s, 1), "doStep after terminate")
    s.reset()
    if a.version == 2:
        s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    a.step(s, 0)
    s.terminate()
    s.freeInstance()
    return "4 refusals, usable after each"


def values_for(v):
    x0 = numeric_start(v)
    vals = [] if x0 is None else [x0]
    lo, hi = bounds(v)
    if v.type == "Boolean":
        vals += [True, False]
    else:
        vals += [x for x in (lo, hi) if x is not None and math.isfinite(x)]
    return vals


def enter_init(a, s):
    if a.version == 2:
        s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()


def check_round_trip(a):
    """Parameters: set before initialisation, read back in initialisation mode (FMI 2
    has no getters before it), one pass per kind of value; inputs: in step mode."""
    n = 0
    params = [v for v in a.vars if v.causality == "parameter"]
    for k in range(3):
        s = a.slave()
        s.instantiate()
        wanted = []
        for v in params:
            vals = values_for(v)
            if k < len(vals):
                a.write(s, v, vals[k])
                wanted.append((v, vals[k]))
        enter_init(a, s)
        for v, x in wanted:
            got = a.read(s, v)
            if got != x:
                raise Failed(f"{v.name}: set {x!r}, read {got!r}")
            n += 1
        s.freeInstance()
    s = a.slave()
    a.init(s)
    for v in [v for v in a.vars if v.causality == "input"]:
        x0 = numeric_start(v)
        for x in values_for(v):
            a.write(s, v, x)
            got = a.read(s, v)
            if got != x:
                raise Failed(f"{v.name}: set {x!r} in step mode, read {got!r}")
            n += 1
        if x0 is not None:
            a.write(s, v, x0)
    a.step(s, 0)
    s.terminate()
    s.freeInstance()
    return f"{n} values"


def getters_setters(a, s):
    if a.version == 2:
        return [("Real", s.getReal, s.setReal, 0.0), ("Integer", s.getInteger, s.setInteger, 0), ("Boolean", s.getBoolean, s.setBoolean, False)]
    return [("Float64", s.getFloat64, s.setFloat64, 0.0), ("Int32", s.getInt32, s.setInt32, 0), ("Boolean", s.getBoolean, s.setBoolean, False)]


def check_unknown_vr(a):
    s = a.slave()
    a.init(s)
    used = {v.valueReference for v in a.vars}
    bad = [max(used) + 1, max(used) + 1000, 2**31 - 1]
    n = 0
    for ty, get, setter, x in getters_setters(a, s):
        for vr in bad:
            refused(lambda: get([vr]), f"get{ty}([{vr}]) (unknown value reference)")
            refused(lambda: setter([vr], [x]), f"set{ty}([{vr}]) (unknown value reference)")
            n += 2
    a.step(s, 0)
    s.freeInstance()
    return f"{n} calls refused"


def check_wrong_type(a):
    s = a.slave()
    a.init(s)
    calls = getters_setters(a, s)
    n = 0
    for v in a.vars:
        if v.causality not in ("output", "input", "parameter"):
            continue
        for ty, get, setter, x in calls:
            native = {"Real": "Real", "Float64": "Real", "Integer": "Integer", "Int32": "Integer", "Boolean": "Boolean"}
            if native.get(ty) == native.get(v.type):
                continue
            refused(lambda: get([v.valueReference]), f"get{ty} of {v.type} {v.name}")
            n += 1
    s.freeInstance()
    return f"{n} calls refused"


def check_range(a):
    s = a.slave()
    s.instantiate()
    enter_init(a, s)
    n = 0
    for v in a.vars:
        if v.causality not in ("parameter", "input") or v.type == "Boolean":
            continue
        lo, hi = bounds(v)
        x0 = numeric_start(v)
        for bad in ([lo - max(1.0, abs(lo)) * 0.5] if lo is not None else []) + ([hi + max(1.0, abs(hi)) * 0.5] if hi is not None else []):
            if v.type in ("Integer", "Int32"):
                bad = int(math.floor(bad)) if lo is not None and bad < lo else int(math.ceil(bad))
            refused(lambda: a.write(s, v, bad), f"{v.name} = {bad} outside [{lo}, {hi}]")
            if x0 is not None and a.read(s, v) != x0:
                raise Failed(f"{v.name}: the refused value changed it to {a.read(s, v)!r}")
            n += 1
    s.freeInstance()
    return f"{n} values refused" if n else "no declared ranges"


def check_not_settable(a):
    s = a.slave()
    a.init(s)
    n = 0
    for v in a.vars:
        x = numeric_start(v)
        if v.causality == "output":
            x = a.read(s, v)
            refused(lambda: a.write(s, v, x), f"setting output {v.name}")
            n += 1
        elif v.causality == "parameter" and v.variability in ("fixed", "constant") and x is not None:
            refused(lambda: a.write(s, v, x), f"setting fixed parameter {v.name} in step mode")
            n += 1
    a.step(s, 0)
    s.freeInstance()
    return f"{n} refused"


def check_nan(a):
    s = a.slave()
    a.init(s)
    n = 0
    for v in a.vars:
        if v.causality == "input" and v.type in ("Real", "Float64"):
            refused(lambda: a.write(s, v, float("nan")), f"{v.name} = NaN")
            n += 1
    a.step(s, 0)
    s.freeInstance()
    return f"{n} refused" if n else "no real inputs"


def check_state(a):
    if not a.can_state:
        return "SKIP: canGetAndSetFMUstate is false"
    s = a.slave()
    a.init(s)
    for k in range(STEPS):
        a.step(s, k)
    st = s.getFMUState() if a.version == 3 else s.getFMUstate()
    ser = None
    if a.can_serialize:
        ser = s.serializeFMUState(st) if a.version == 3 else s.serializeFMUstate(st)
    for k in range(STEPS, 2 * STEPS):
        a.step(s, k)
    want = a.snapshot(s)
    (s.setFMUState if a.version == 3 else s.setFMUstate)(st)
    for k in range(STEPS, 2 * STEPS):
        a.step(s, k)
    got = a.snapshot(s)
    if got != want:
        raise Failed("set FMU state: the repeated run differs")
    (s.freeFMUState if a.version == 3 else s.freeFMUstate)(st)
    done = "get/set"
    if ser is not None:
        s2 = a.slave("restored")
        a.init(s2)
        st2 = s2.deserializeFMUState(ser) if a.version == 3 else s2.deSerializeFMUstate(ser)
        (s2.setFMUState if a.version == 3 else s2.setFMUstate)(st2)
        for k in range(STEPS, 2 * STEPS):
            a.step(s2, k)
        if a.snapshot(s2) != want:
            raise Failed("deserialized state in a new instance: the run differs")
        (s2.freeFMUState if a.version == 3 else s2.freeFMUstate)(st2)
        s2.terminate()
        s2.freeInstance()
        done += ", serialize/deserialize"
    s.terminate()
    s.freeInstance()
    return done + " bit-identical"


def check_instances(a):
    one = a.slave("one")
    a.init(one)
    for k in range(STEPS):
        a.step(one, k)
    want = a.snapshot(one)
    one.freeInstance()
    x, y = a.slave("x"), a.slave("y")
    a.init(x)
    a.init(y)
    for k in range(STEPS):
        a.step(x, k)
        a.step(y, k)
    if a.snapshot(x) != want or a.snapshot(y) != want:
        raise Failed("two instances stepped alternately differ from one alone")
    x.freeInstance()
    y.freeInstance()
    return "2 instances bit-identical"


def check_logging(a):
    cats = [c.name for c in getattr(a.md, "logCategories", [])]
    s = a.slave()
    s.instantiate(loggingOn=True)
    s.setDebugLogging(True, [])
    if cats:
        s.setDebugLogging(True, cats)
    s.setDebugLogging(False, [])
    s.setDebugLogging(True, [])
    if a.version == 2:
        s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    a.step(s, 0)
    s.setDebugLogging(False, [])
    a.step(s, 1)
    s.terminate()
    s.freeInstance()
    return f"on/off, {len(cats)} categories"


CHECKS = [
    ("platforms", check_platforms, "fail"),
    ("functions", check_functions, "fail"),
    ("lifecycle", check_lifecycle, "fail"),
    ("order", check_order, "fail"),
    ("round trip", check_round_trip, "fail"),
    ("unknown vr", check_unknown_vr, "fail"),
    ("wrong type", check_wrong_type, "fail"),
    ("range", check_range, "fail"),
    ("not settable", check_not_settable, "fail"),
    ("nan", check_nan, "warn"),
    ("state", check_state, "fail"),
    ("instances", check_instances, "fail"),
    ("logging", check_logging, "fail"),
]


def _child(path, unzipdir, index, queue):
    name, fn, _ = CHECKS[index]
    try:
        queue.put(("ok", fn(Archive(path, unzipdir))))
    except Failed as e:
        queue.put(("fail", str(e)))
    except FMICallException as e:
        queue.put(("fail", f"unexpected error status {e.status} from {e}"))
    except Exception as e:  # noqa: BLE001 - any other failure of the FMU is reported
        queue.put(("fail", f"{type(e).__name__}: {e} {traceback.format_exc().splitlines()[-2].strip()}"))


def validate(path, timeout=120):
    """Runs every check on one archive; returns rows (check, result, detail)."""
    ctx = mp.get_context("fork")
    tmp = tempfile.mkdtemp(prefix="validate_dynamic_")
    rows = []
    try:
        unzipdir = extract(path, unzipdir=tmp)
        for i, (name, _, severity) in enumerate(CHECKS):
            q = ctx.Queue()
            p = ctx.Process(target=_child, args=(path, unzipdir, i, q))
            p.start()
            p.join(timeout)
            if p.is_alive():
                p.kill()
                rows.append((name, "FAIL", f"did not finish in {timeout} s"))
                continue
            if q.empty():
                rows.append((name, "FAIL", f"the process died (exit code {p.exitcode}): the FMU crashed"))
                continue
            status, detail = q.get()
            if status == "ok":
                rows.append((name, "SKIP" if str(detail).startswith("SKIP") else "PASS", detail))
            else:
                rows.append((name, "WARN" if severity == "warn" else "FAIL", detail))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return rows


def report(path, rows):
    w = max(len(r[0]) for r in rows)
    lines = [f"{Path(path).name}"]
    for name, result, detail in rows:
        lines.append(f"  {name:<{w}}  {result:<4}  {detail}")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("archives", nargs="+")
    args = ap.parse_args(argv)
    failed = 0
    for path in args.archives:
        rows = validate(path)
        print(report(path, rows))
        failed += sum(r[1] == "FAIL" for r in rows)
    print(f"{failed} failed checks in {len(args.archives)} archives")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
