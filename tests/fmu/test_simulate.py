"""fmpy.simulate_fmu runs both archives with the built-in arm (the default experiment:
a 4 s start-up ramp from rest, then the 1/4 Hz lift of sec 2.6 at 4.54 kg, variable
recruitment, the rig's hardware-set tuning) and reproduces
the reference results that the Rust in-process loop wrote into the archive."""
import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import reference_results, rms


def _simulate(fmu):
    # For co-simulation fmpy's communication step is the output interval: 1 ms, the
    # default experiment's step, as the reference results use; keep every 10th sample
    # (the reference results are stored at 10 ms).
    r = simulate_fmu(fmu, output_interval=1e-3, stop_time=16.0)
    return r[::10]


@pytest.fixture(scope="module")
def runs(fmu2, fmu3):
    return {2: _simulate(fmu2), 3: _simulate(fmu3)}


@pytest.mark.parametrize("version", [2, 3])
def test_simulate_fmu_matches_the_rust_reference_results(version, runs, fmu2, fmu3):
    r = runs[version]
    ref = reference_results(fmu2 if version == 2 else fmu3)
    assert len(r) == len(ref)
    np.testing.assert_allclose(r["time"], ref["time"], rtol=0, atol=1e-9)
    compared = 0
    for name in ref.dtype.names[1:]:
        a = np.asarray(r[name], dtype=float)
        np.testing.assert_allclose(a, ref[name], rtol=1e-12, atol=1e-12, err_msg=name)
        compared += 1
    assert compared > 80


def test_fmi2_and_fmi3_give_identical_results(runs):
    for name in runs[2].dtype.names:
        np.testing.assert_array_equal(np.asarray(runs[2][name], dtype=float), np.asarray(runs[3][name], dtype=float), err_msg=name)


def test_default_experiment_is_a_meaningful_closed_loop_lift(runs):
    r = runs[2]
    t, th, ref = r["time"], r["arm.angle"], r["reference.angle"]
    # Starts on the lower stop with the muscles at full length (theta_0 = -40 deg).
    assert math.isclose(math.degrees(th[0]), -40.0, abs_tol=1e-6)
    # Follows the -25 .. +5 deg lift: after the ramp and the first period the RMS tracking
    # error is a few degrees on the 30 deg swing (5.7 deg measured with the preset's
    # Tyreus-Luyben PI gains, which overshoot the top), and the arm covers the stroke.
    late = t >= 8.0  # after the ramp and the first lift period
    err = np.degrees(th[late] - ref[late])
    assert rms(err) < 8.0, rms(err)
    assert math.degrees(th[late].max()) > 2.0
    assert math.degrees(th[late].min()) < -20.0
    # Variable recruitment at 4.54 kg uses RL1 and RL2, not RL3 (Table 2.2: 27/73/0), and
    # shifts up and back down each cycle (the rig's tuning, the default).
    lvl = r["recruitment.level"]
    assert lvl[late].max() == 2 and lvl[late].min() == 1
    assert r["recruitment.shift_count"][-1] >= 4
    # Holding 4.54 kg at L = 0.46 m over R = 35.6 mm takes about 578 N on average
    # (sec 3.2); over the lift the mean bundle tension is of that order.
    mean_f = float(np.mean(r["bundle.tension"][late]))
    assert 300.0 < mean_f < 1200.0, mean_f
    # Energy accumulators are monotonic and the fluid energy exceeds the useful work.
    w, e = r["energy.positive_work"], r["energy.supply"]
    assert np.all(np.diff(w) >= -1e-12) and w[-1] > 0
    assert e[-1] > w[-1] > 0
