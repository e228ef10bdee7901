"""The dynamic validation suite (validate_dynamic.py) passes every archive this project
builds, and fails a deliberately broken one: a C FMU (dynamic/lenient_fmu.c, compiled here
against fmpy's FMI 2 headers) that is sound except that it returns OK for an unknown value
reference, which static validation cannot see."""
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy.validation import validate_fmu

from conftest import BUILD

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import validate_dynamic  # noqa: E402

ARCHIVES = sorted(BUILD.glob("*-fmi[23].fmu"))

LENIENT_XML = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Lenient" guid="{5f0a3d1e-0000-4000-8000-00000000000b}" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Lenient" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="tau" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real start="0.1" min="0.001" max="10"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3"/></Outputs><InitialUnknowns><Unknown index="3"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>
"""


@pytest.fixture(scope="module")
def lenient(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("lenient")
    headers = Path(fmpy.__file__).parent / "c-code"
    so = tmp / "Lenient.so"
    subprocess.run(["gcc", "-O2", "-shared", "-fPIC", f"-I{headers}", str(HERE / "dynamic" / "lenient_fmu.c"), "-o", str(so), "-lm"], check=True)
    fmu = tmp / "Lenient.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", LENIENT_XML)
        z.write(so, "binaries/linux64/Lenient.so")
    return str(fmu)


def test_all_six_archives_are_built():
    names = {p.name for p in ARCHIVES}
    for m in ("HydraulicMuscleBundle", "MuscleArm", "RecruitmentController"):
        for v in (2, 3):
            assert f"{m}-fmi{v}.fmu" in names, names


@pytest.mark.parametrize("archive", ARCHIVES, ids=lambda p: p.name)
def test_every_archive_passes_the_dynamic_suite(archive):
    rows = validate_dynamic.validate(str(archive))
    table = validate_dynamic.report(str(archive), rows)
    assert [r for r in rows if r[1] != "PASS"] == [], table
    assert len(rows) == len(validate_dynamic.CHECKS)


def test_the_suite_fails_an_archive_that_accepts_unknown_value_references(lenient):
    # the static validator finds nothing wrong with it
    assert validate_fmu(lenient) == []
    rows = {name: (result, detail) for name, result, detail in validate_dynamic.validate(lenient)}
    assert rows["unknown vr"][0] == "FAIL", rows
    assert "returned OK, expected an error" in rows["unknown vr"][1]
    # what it does right is recognised as right
    for check in ("functions", "lifecycle", "order", "range", "instances"):
        assert rows[check][0] == "PASS", (check, rows[check])
    assert rows["state"][0] == "SKIP"
    r = subprocess.run([sys.executable, str(HERE / "validate_dynamic.py"), lenient], capture_output=True, text=True, timeout=300)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "unknown vr" in r.stdout and "FAIL" in r.stdout
