"""libcosim (the Open Simulation Platform's co-simulation library, through libcosimpy)
loads and co-simulates the FMI 2 archive with the built-in arm; its results equal an
fmpy master loop with the same (constant, integer-nanosecond) step."""
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from conftest import vr_by_name

STEP_NS = 1_000_000  # 1 ms
T_END_NS = 6_000_000_000  # 6 s: the 4 s start-up ramp and half a lift
NAMES = ["arm.angle", "reference.angle", "bundle.tension", "unit[1].pressure", "supply.flow", "energy.supply"]


def test_libcosim_cosimulates_the_fmi2_archive(fmu2):
    md = read_model_description(fmu2)
    vr = vr_by_name(md)
    refs = [vr[n] for n in NAMES]

    ex = CosimExecution.from_step_size(step_size=STEP_NS)
    slave = CosimLocalSlave(fmu_path=fmu2, instance_name="bundle")
    idx = ex.add_local_slave(local_slave=slave)
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    names = {v.name.decode() for v in ex.slave_variables(idx)}
    assert {"arm.angle", "fiber[6].tension", "controller.level[3].outer.kp"} <= names
    assert ex.simulate_until(target_time=T_END_NS)
    got = np.array(obs.last_real_values(slave_index=idx, variable_references=refs))
    level = obs.last_integer_values(slave_index=idx, variable_references=[vr["recruitment.shift_count"]])[0]

    # The same run in an fmpy loop with the constant step libcosim uses.
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu2), modelIdentifier="HydraulicMuscleBundle", instanceName="ref")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    h = STEP_NS * 1e-9
    for k in range(T_END_NS // STEP_NS):
        s.doStep(currentCommunicationPoint=k * STEP_NS * 1e-9, communicationStepSize=h)
    want = np.array(s.getReal(refs))
    shifts = s.getInteger([vr["recruitment.shift_count"]])[0]
    s.terminate()
    s.freeInstance()

    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    assert level == shifts > 0
    assert got[2] > 100.0, "the bundle is holding the load"
