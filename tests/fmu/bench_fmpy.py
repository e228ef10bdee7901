"""Wall time of a 60 s fmpy simulation of HydraulicMuscleBundle (FMI 2, built-in arm,
default configuration) at 1 ms output (= communication) interval, beside the same fmpy
loop over a trivial FMU (one first-order lag, tests/fmu/bench/trivial_fmu.c, compiled here
with gcc against fmpy's FMI 2 headers). Both record one output. Prints figures; asserts
nothing. Usage: python tests/fmu/bench_fmpy.py [build/fmu/HydraulicMuscleBundle-fmi2.fmu]"""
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
    t0 = time.perf_counter()
    r = simulate_fmu(fmu, stop_time=STOP, output_interval=INTERVAL, output=output)
    return time.perf_counter() - t0, len(r)


def main():
    hmb = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build" / "fmu" / "HydraulicMuscleBundle-fmi2.fmu")
    with tempfile.TemporaryDirectory() as tmp:
        trivial = build_trivial(tmp)
        t_triv, n1 = timed(trivial, ["y"])
        t_hmb, n2 = timed(hmb, ["arm.angle"])
        t_triv2, _ = timed(trivial, ["y"])
    t_triv = min(t_triv, t_triv2)
    print(f"fmpy simulate_fmu, {STOP:.0f} s at {INTERVAL * 1e3:.0f} ms output/communication interval, one recorded output:")
    print(f"  trivial FMU:           {t_triv:.3f} s wall ({n1} samples, {t_triv / n1 * 1e6:.1f} us per step)")
    print(f"  HydraulicMuscleBundle: {t_hmb:.3f} s wall ({n2} samples, {t_hmb / n2 * 1e6:.1f} us per step)")
    print(f"  ratio: {t_hmb / t_triv:.2f}x (target <= 1.5x)")


if __name__ == "__main__":
    main()
