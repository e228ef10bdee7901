"""The archives pass the validators of fmpy and fmu-manipulation-toolbox. (Validators
read the XML only; the other tests load the binary.)"""
import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu


@pytest.mark.parametrize("version", [2, 3])
def test_fmpy_validate_reports_no_problem(version, fmu2, fmu3):
    fmu = fmu2 if version == 2 else fmu3
    assert validate_fmu(fmu) == []
    md = read_model_description(fmu)
    assert md.fmiVersion == ("2.0" if version == 2 else "3.0")
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert float(md.defaultExperiment.stopTime) == 16.0


@pytest.mark.parametrize("version", [2, 3])
def test_fmutool_check_reports_no_problem(version, fmu2, fmu3):
    fmu = fmu2 if version == 2 else fmu3
    fmutool = Path(sys.executable).parent / "fmutool"
    r = subprocess.run([str(fmutool), "-input", fmu, "-check"], capture_output=True, text=True, timeout=300)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert f"compliant with FMI-{version}.0" in out, out
    assert f"No semantic error against the FMI-{version} standard" in out, out
    bad = [l for l in out.splitlines() if "ERROR" in l or "WARNING" in l]
    assert bad == [], out


@pytest.mark.parametrize("version", [2, 3])
def test_every_real_has_a_unit_and_every_variable_a_description(version, fmu2, fmu3):
    md = read_model_description(fmu2 if version == 2 else fmu3)
    units = {u.name for u in md.unitDefinitions}
    for u in ("bar", "psi", "deg", "mm", "lbf"):
        assert any(d.name == u for unit in md.unitDefinitions for d in unit.displayUnits), u
    for v in md.modelVariables:
        assert v.description, v.name
        if v.type in ("Real", "Float64"):
            # Units are carried by the declared type (the FMI 3 parser of the `fmi`
            # crate rejects `unit` on <Float64>).
            assert v.declaredType is not None, v.name
            assert v.declaredType.unit in units, (v.name, v.declaredType.unit)
