"""ssp/HydraulicArm.ssp: the controller, bundle and arm archives wired by SSP 1.0.

The description and every parameter set validate against the SSP 1.0 schemas (fmpy's
bundled copies of SystemStructureDescription.xsd and SystemStructureParameterValues.xsd,
byte-identical to the Modelica Association's v1.0.1). libcosim (libcosimpy's
CosimExecution.from_ssp_file) and fmpy (fmpy.ssp.simulate_ssp) run the system; both
masters step every FMU from the values of the previous communication point, so at the
1 ms step the arm angle must match the single archive with its built-in arm within the
issue's 0.5 deg RMS over the 4.54 kg lift (measured: a few hundredths of a degree)."""
import math
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import ParameterSet, read_ssd, read_ssv
from fmpy.ssp.simulation import simulate_ssp

from conftest import BUILD, ROOT, rms

SSP = ROOT / "ssp" / "HydraulicArm.ssp"
STEP = 1e-3
EVERY = 10  # compare every 10 ms


@pytest.fixture(scope="module")
def ssp():
    if not SSP.is_file():
        pytest.fail(f"{SSP} is missing: run scripts/build-fmu.sh first")
    return str(SSP)


def single_archive(t_end, params):
    """The bundle archive with its built-in arm, the same configuration: arm angle every
    EVERY steps."""
    f = str(BUILD / "HydraulicMuscleBundle-fmi2.fmu")
    md = read_model_description(f)
    vr = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(f), modelIdentifier="HydraulicMuscleBundle", instanceName="single")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    for name, value in params.items():
        r, t = vr[name]
        (s.setReal if t == "Real" else s.setInteger)([r], [value])
    s.enterInitializationMode()
    s.exitInitializationMode()
    out = []
    for k in range(int(round(t_end / STEP))):
        s.doStep(currentCommunicationPoint=k * STEP, communicationStepSize=STEP)
        if (k + 1) % EVERY == 0:
            out.append(s.getReal([vr["arm.angle"][0]])[0])
    s.terminate()
    s.freeInstance()
    return np.array(out)


def bindings(ssd, extra=()):
    """The SSD's parameter bindings as one fmpy ParameterSet (fmpy 0.3.32's simulate_ssp
    applies only a parameter_set argument, with names `Component.variable`): component
    bindings first, then the system's, which take precedence (SSP 1.0 sec 5.3.3), then
    `extra` sets (system level)."""
    ps = ParameterSet(name="bindings")

    def add(params, prefix):
        for p in params:
            ps.parameters.append(type(p)(name=prefix + p.name, type=p.type, value=p.value, unit=p.unit))

    for c in ssd.system.elements:
        for b in c.parameterBindings:
            for pv in b.parameterValues:
                add(pv.parameters, c.name + ".")
    for b in ssd.system.parameterBindings:
        for pv in b.parameterValues:
            add(pv.parameters, "")
    for s in extra:
        add(s.parameters, "")
    # later entries win: keep the last value of each name
    last = {p.name: p for p in ps.parameters}
    ps.parameters = list(last.values())
    return ps


def test_the_description_and_every_parameter_set_validate_against_the_ssp_1_0_schemas(ssp):
    ssd = read_ssd(ssp, validate=True)  # also reads and validates the bound .ssv files
    assert ssd.version == "1.0"
    assert [c.name for c in ssd.system.elements] == ["Controller", "Bundle", "Arm"]
    with zipfile.ZipFile(ssp) as z:
        names = z.namelist()
    ssvs = [n for n in names if n.endswith(".ssv")]
    assert len(ssvs) == 9, ssvs  # 2 component sets, 5 loads, VR and SEM
    for n in ssvs:
        read_ssv(ssp, resource=n, validate=True)
    for m in ("RecruitmentController", "HydraulicMuscleBundle", "MuscleArm"):
        assert f"resources/{m}-fmi2.fmu" in names
    assert "documentation/index.html" in names


def test_every_connection_joins_an_output_to_an_input_of_the_same_unit(ssp):
    ssd = read_ssd(ssp)
    with zipfile.ZipFile(ssp) as z:
        xml = z.read("SystemStructure.ssd").decode()
    units = {}
    for c in ssd.system.elements:
        md = read_model_description(str(BUILD / c.source.split("/")[-1]))
        vars_ = {v.name: v for v in md.modelVariables}
        for k in c.connectors:
            v = vars_[k.name]
            assert v.causality == k.kind, (c.name, k.name)
            units[(c.name, k.name)] = v.declaredType.unit if v.declaredType is not None else None
    for conn in ssd.system.connections:
        a, b = (conn.startElement, conn.startConnector), (conn.endElement, conn.endConnector)
        assert units[a] == units[b], (a, b)
        assert f'<ssc:Real unit="{units[a]}"/>' in xml


def test_libcosim_runs_the_system_and_matches_the_single_archive(ssp):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    t_end = 16.0
    ex = CosimExecution.from_ssp_file(ssp, step_size=int(STEP * 1e9))
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    assert set(idx) == {"Controller", "Bundle", "Arm"}
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    arm = {v.name.decode(): v.reference for v in ex.slave_variables(idx["Arm"])}
    ctl = {v.name.decode(): v.reference for v in ex.slave_variables(idx["Controller"])}
    angle = []
    for _ in range(int(round(t_end / STEP)) // EVERY):
        assert ex.step(EVERY)
        angle.append(obs.last_real_values(slave_index=idx["Arm"], variable_references=[arm["arm.angle"]])[0])
    shifts = obs.last_integer_values(slave_index=idx["Controller"], variable_references=[ctl["recruitment.shift_count"]])[0]
    ref = single_archive(t_end, {"controller.gain_source": 1, "controller.gain_set": 1})
    d = np.degrees(np.array(angle) - ref)
    assert rms(d) < 0.5, f"RMS {rms(d):.4f} deg"
    assert np.degrees(max(angle)) > 0.0 and shifts > 0, "it lifts, with recruitment shifts"


@pytest.mark.parametrize("extra,params,t_end", [
    ((), {}, 8.0),
    (("resources/load_9.07kg.ssv", "resources/recruitment_sem.ssv"),
     {"arm.load_mass": 9.07, "recruitment.mode": 0}, 6.0),
])
def test_fmpy_simulate_ssp_runs_the_system_and_matches_the_single_archive(ssp, extra, params, t_end):
    ssd = read_ssd(ssp)
    sets = [read_ssv(ssp, resource=r) for r in extra]
    ps = bindings(ssd, sets)
    r = simulate_ssp(ssp, stop_time=t_end, step_size=STEP, parameter_set=ps)
    # fmpy's row k holds the values after step k
    angle = r["Arm.arm.angle"][EVERY - 1::EVERY]
    ref = single_archive(t_end, {"controller.gain_source": 1, "controller.gain_set": 1, **params})
    d = np.degrees(angle[: len(ref)] - ref)
    assert rms(d) < 0.5, f"RMS {rms(d):.4f} deg"
    assert np.degrees(angle.max()) > -20.0, "the arm is lifted off its stop"
