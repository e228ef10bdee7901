"""A step-by-step fmpy master loop (FMU2Slave / FMU3Slave) drives both archives with an
external plant written here: the reduced 1-DOF arm of the rig (Eq 3.2) with the 4.54 kg
load at L = 0.46 m, tendon lever arm R = 35.6 mm, muscles at full length at -40 deg. The
loop feeds the FMU the measured angle and rate and every fiber's chord and chord rate,
reads every fiber's tension, and integrates the arm."""
import math

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from conftest import rms, vr_by_name

G = 9.80665
R, THETA0, L0 = 0.0356, math.radians(-40.0), 0.1778
MASS, L, J_ARM = 4.54, 0.46, 0.094
DAMPING = 0.05
N_FIBERS = 6
H = 1e-3
T_END = 8.0


class Arm:
    """theta'' = (F R cos(theta) - m g L cos(theta) - c theta') / (J + m L^2), with a
    hard stop at theta_0 (the muscles cannot be longer than full length)."""

    def __init__(self):
        self.theta, self.omega = THETA0, 0.0
        self.inertia = J_ARM + MASS * L * L

    def chords(self):
        x = R * (math.sin(self.theta) - math.sin(THETA0))
        return L0 - x, -R * math.cos(self.theta) * self.omega

    def step(self, tension, h, substeps=4):
        dt = h / substeps
        for _ in range(substeps):
            torque = (tension * R - MASS * G * L) * math.cos(self.theta) - DAMPING * self.omega
            self.omega += dt * torque / self.inertia
            self.theta += dt * self.omega
            if self.theta < THETA0:
                self.theta, self.omega = THETA0, max(self.omega, 0.0)


def run(fmu, version):
    md = read_model_description(fmu)
    vr = vr_by_name(md)
    d = extract(fmu)
    cls = FMU2Slave if version == 2 else FMU3Slave
    # fmpy keeps the FMI 3 instantiationToken in `guid` too.
    s = cls(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"loop{version}")
    s.instantiate()
    if version == 2:
        s.setupExperiment(startTime=0.0)
        s.setInteger([vr["plant.mode"]], [0])
        s.setBoolean([vr["plant.external_chords"]], [True])
        s.enterInitializationMode()
    else:
        s.setInt32([vr["plant.mode"]], [0])
        s.setBoolean([vr["plant.external_chords"]], [True])
        s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    chord_vr = [vr[f"fiber[{k}].chord_input"] for k in range(1, N_FIBERS + 1)]
    rate_vr = [vr[f"fiber[{k}].chord_rate_input"] for k in range(1, N_FIBERS + 1)]
    tension_vr = [vr[f"fiber[{k}].tension"] for k in range(1, N_FIBERS + 1)]
    out_vr = [vr["reference.angle"], vr["bundle.tension"], vr["arm.angle"]]
    level_vr = [vr["recruitment.level"]]
    get_int = s.getInteger if version == 2 else s.getInt32
    arm = Arm()
    rows = []
    n = int(round(T_END / H))
    for k in range(n):
        t = k * H
        c, cr = arm.chords()
        set_real = s.setReal if version == 2 else s.setFloat64
        set_real([vr["angle"], vr["angular_rate"]] + chord_vr + rate_vr, [arm.theta, arm.omega] + [c] * N_FIBERS + [cr] * N_FIBERS)
        s.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        get = s.getReal if version == 2 else s.getFloat64
        tensions = get(tension_vr)
        ref, total, measured = get(out_vr)
        level = get_int(level_vr)[0]
        rows.append((t + H, arm.theta, ref, sum(tensions), total, measured, level))
        arm.step(sum(tensions), H)
    s.terminate()
    s.freeInstance()
    return np.array(rows)


@pytest.fixture(scope="module")
def loops(fmu2, fmu3):
    return {2: run(fmu2, 2), 3: run(fmu3, 3)}


@pytest.mark.parametrize("version", [2, 3])
def test_external_python_arm_closes_the_loop(version, loops):
    r = loops[version]
    t, theta, ref, tension_sum, total, measured, level = r.T
    # The FMU's total tension is the sum of the per-fiber tensions it reports, and the
    # angle it reports is the one the master fed it.
    np.testing.assert_allclose(tension_sum, total, rtol=1e-12, atol=1e-9)
    np.testing.assert_array_equal(measured, theta)
    late = t >= 4.0
    err = np.degrees(theta[late] - ref[late])
    assert rms(err) < 8.0, rms(err)
    assert math.degrees(theta.max()) > 0.0, "lifts the 4.54 kg load above horizontal"
    # variable recruitment recruits and releases a unit every cycle (Table 2.2 at 4.54 kg:
    # RL1 and RL2)
    assert level.max() >= 2 and level[late].min() == 1, "variable recruitment shifts"
    # Holding m g L / R = 576 N: the average tension over the late cycles is of that order.
    assert 300 < float(np.mean(total[late])) < 1200


def test_fmi2_and_fmi3_master_loops_agree_exactly(loops):
    np.testing.assert_array_equal(loops[2], loops[3])
