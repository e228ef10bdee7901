"""The example of docs/systems.md: a user-written controller drives HydraulicMuscleBundle through
the external-controller mode (controller.mode 3) and lifts the load on the built-in arm;
commands outside the valve's +-10 V are refused and leave the held command unchanged."""
import math
import os
import re

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from conftest import BUILD, ROOT


def readme_example():
    text = (ROOT / "docs" / "systems.md").read_text()
    m = re.search(r"<!-- external-controller-example -->\s*```python\n(.*?)```", text, re.S)
    assert m, "docs/systems.md has no external-controller example"
    return m.group(1)


def test_the_systems_doc_example_tracks_the_lift_with_the_users_controller(capsys):
    code = readme_example()
    ns = {}
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        exec(compile(code, "docs/systems.md", "exec"), ns)
    finally:
        os.chdir(cwd)
    out = capsys.readouterr().out
    assert "RMS tracking error" in out
    # the user's PI holds the 1/4 Hz lift within about a degree (measured 0.6 deg)
    assert ns["rms"] < 1.5, out
    assert len(ns["errors"]) == 4000


def test_valve_commands_outside_the_valves_range_are_refused():
    fmu = str(BUILD / "HydraulicMuscleBundle-fmi2.fmu")
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="HydraulicMuscleBundle", instanceName="ext")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.setInteger([vr["controller.mode"]], [3])
    s.enterInitializationMode()
    s.exitInitializationMode()
    v2 = vr["unit[2].valve_command_input"]
    s.setReal([v2], [4.0])
    for bad in (10.5, -12.0, float("nan")):
        with pytest.raises(FMICallException):
            s.setReal([v2], [bad])
        assert s.getReal([v2])[0] == 4.0
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert s.getReal([vr["unit[2].valve_command"]])[0] == 4.0, "the bundle holds the user's command"
    assert s.getReal([vr["unit[1].valve_command"]])[0] == -5.0, "unit 1 at its start value: vented"
    assert s.getReal([vr["control.command"]])[0] == 0.0, "the bundle's own law does not run"
    s.terminate()
    s.freeInstance()
