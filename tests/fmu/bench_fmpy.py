"""Wall time of a 60 s fmpy simulation of HydraulicMuscleBundle (FMI 2, built-in arm,
default configuration) at 1 ms output (= communication) interval, beside the same fmpy
loop over a trivial FMU (one first-order lag, tests/fmu/bench/trivial_fmu.c, compiled here
with gcc against fmpy's FMI 2 headers). Both record one output; a third row records
fmpy's default (every output variable of the model). Three interleaved rounds, medians of
wall and process CPU time (the machine's other load inflates wall time far more). Each
simulate_fmu call also pays a fixed cost (unzipping the archive, reading and validating its
modelDescription.xml, loading the library, instantiating and initialising): a one-step run
of each FMU measures it, so that the loop's own ratio (the 60 s run less the fixed cost)
is printed beside the whole run's. fmpy takes the same path for both FMUs (same calls per
step: one doStep, one getReal; no inputs are set, no events): the loop's difference is the
FMU's own time in those two calls. Prints figures; asserts nothing. Usage: python tests/fmu/bench_fmpy.py [build/fmu/HydraulicMuscleBundle-fmi2.fmu]"""
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import fmpy
from fmpy import simulate_fmu

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
STOP = 60.0
INTERVAL = 1e-3

TRIVIAL_XML = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Trivial" guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Trivial" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="tau" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real start="0.1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3"/></Outputs><InitialUnknowns><Unknown index="3"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>
"""


def build_trivial(tmp):
    headers = Path(fmpy.__file__).parent / "c-code"
    so = Path(tmp) / "Trivial.so"
    subprocess.run(["gcc", "-O2", "-shared", "-fPIC", f"-I{headers}", str(HERE / "bench" / "trivial_fmu.c"), "-o", str(so), "-lm"], check=True)
    fmu = Path(tmp) / "Trivial.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", TRIVIAL_XML)
        z.write(so, "binaries/linux64/Trivial.so")
    return str(fmu)


def timed(fmu, output):
    simulate_fmu(fmu, stop_time=1.0, output_interval=INTERVAL, output=output)  # warm-up (extraction, imports)
    t0, c0 = time.perf_counter(), time.process_time()
    r = simulate_fmu(fmu, stop_time=STOP, output_interval=INTERVAL, output=output)
    return time.perf_counter() - t0, time.process_time() - c0, len(r), len(r.dtype.names) - 1


def fixed_cost(fmu, output):
    """Median process CPU time of a one-step simulate_fmu call, s (after a warm-up)."""
    simulate_fmu(fmu, stop_time=INTERVAL, output_interval=INTERVAL, output=output)
    ts = []
    for _ in range(7):
        c0 = time.process_time()
        simulate_fmu(fmu, stop_time=INTERVAL, output_interval=INTERVAL, output=output)
        ts.append(time.process_time() - c0)
    return median(ts)


def median(xs):
    return sorted(xs)[len(xs) // 2]


def main():
    hmb = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build" / "fmu" / "HydraulicMuscleBundle-fmi2.fmu")
    runs = {"trivial": [], "hmb": [], "hmb_all": []}
    with tempfile.TemporaryDirectory() as tmp:
        trivial = build_trivial(tmp)
        for _ in range(3):
            runs["trivial"].append(timed(trivial, ["y"]))
            runs["hmb"].append(timed(hmb, ["arm.angle"]))
            runs["hmb_all"].append(timed(hmb, None))
        fixed = {"trivial": fixed_cost(trivial, ["y"]), "hmb": fixed_cost(hmb, ["arm.angle"])}
    fig = {k: (median([r[0] for r in v]), median([r[1] for r in v]), v[0][2], v[0][3]) for k, v in runs.items()}
    print(f"fmpy simulate_fmu, {STOP:.0f} s at {INTERVAL * 1e3:.0f} ms output/communication interval (medians of 3):")
    for key, label in [("trivial", "trivial FMU, 1 output:"), ("hmb", "HydraulicMuscleBundle, 1:"), ("hmb_all", "HydraulicMuscleBundle, all:")]:
        wall, cpu, n, outs = fig[key]
        print(f"  {label:28s} {wall:.3f} s wall, {cpu:.3f} s CPU ({n} samples of {outs} outputs, {wall / n * 1e6:.1f} us wall, {cpu / n * 1e6:.1f} us CPU per step)")
    t, h, a = fig["trivial"], fig["hmb"], fig["hmb_all"]
    print(f"  ratio, one output: {h[0] / t[0]:.2f}x wall, {h[1] / t[1]:.2f}x CPU (target <= 1.2x)")
    print(f"  ratio, fmpy's default outputs: {a[0] / t[0]:.2f}x wall, {a[1] / t[1]:.2f}x CPU")
    ft, fh = fixed["trivial"], fixed["hmb"]
    print(f"  fixed cost per simulate_fmu call (one-step run, CPU): trivial {ft * 1e3:.1f} ms, HydraulicMuscleBundle {fh * 1e3:.1f} ms")
    lt, lh = t[1] - ft, h[1] - fh
    print(f"  the loop alone (60 s run less the fixed cost, CPU): trivial {lt / t[2] * 1e6:.2f} us, HydraulicMuscleBundle {lh / h[2] * 1e6:.2f} us per step: {lh / lt:.2f}x")


if __name__ == "__main__":
    main()
