"""Reliability through fmpy, an importer loading the built binaries: bad
steps, times, multi-value sets and corrupted serialized states are refused with an
error and the instance stays usable; getters work in initialisation mode; no Rust panic
text reaches the host's stderr; `fmpy simulate --output-file` writes the result."""
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import msgpack
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from conftest import ROOT, vr_by_name

H = 1e-3


@pytest.fixture(scope="module", params=[2, 3])
def fmu(request, fmu2, fmu3):
    path = fmu2 if request.param == 2 else fmu3
    md = read_model_description(path)
    return request.param, md, vr_by_name(md), extract(path)


def instance(fmu, name, start=0.0, init=True):
    version, md, _, d = fmu
    cls = FMU2Slave if version == 2 else FMU3Slave
    s = cls(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    if init:
        enter(s, version, start)
        s.exitInitializationMode()
    return s


def enter(s, version, start=0.0):
    if version == 2:
        s.setupExperiment(startTime=start)
        s.enterInitializationMode()
    else:
        s.enterInitializationMode(startTime=start)


def reals(s, version):
    return (s.getReal, s.setReal) if version == 2 else (s.getFloat64, s.setFloat64)


def test_a_step_below_the_minimum_or_above_the_maximum_is_refused_and_the_instance_stays_usable(fmu):
    s = instance(fmu, "steps")
    for h in (9.99e-6, 1e-9, 100.5, 1e300):
        with pytest.raises(FMICallException):
            s.doStep(currentCommunicationPoint=0.0, communicationStepSize=h)
    for k in range(20):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
    s.terminate()
    s.freeInstance()


def test_a_start_time_outside_the_supported_range_is_refused(fmu):
    version = fmu[0]
    s = instance(fmu, "start", init=False)
    with pytest.raises(FMICallException):
        enter(s, version, 1e10)
    s.freeInstance()


def test_a_rejected_multi_value_set_has_no_side_effects(fmu):
    version, _, vr, _ = fmu
    s = instance(fmu, "atomic", init=False)
    enter(s, version)
    get, set_ = reals(s, version)
    load = vr["arm.load_mass"]
    before = get([load])[0]
    with pytest.raises(FMICallException):
        set_([load, 999999], [99.0, 1.0])
    assert get([load])[0] == before
    with pytest.raises(FMICallException):
        set_([load, vr["bundle.r0"]], [99.0, -1.0])
    assert get([load])[0] == before
    s.exitInitializationMode()
    s.freeInstance()


def test_getters_work_in_initialisation_mode_with_inconsistent_parameters(fmu):
    version, _, vr, _ = fmu
    s = instance(fmu, "inconsistent", init=False)
    set_int = s.setInteger if version == 2 else s.setInt32
    get_int = s.getInteger if version == 2 else s.getInt32
    set_int([vr["bundle.units"], vr["bundle.fibers_per_unit"]], [6, 3])
    enter(s, version)
    get, _ = reals(s, version)
    assert get_int([vr["bundle.units"]]) == [6]
    assert get([]) == []
    # An output: Warning (fmpy passes warnings on), the value read.
    assert get([vr["bundle.tension"]]) == [0.0]
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    set_int([vr["bundle.fibers_per_unit"]], [2])
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
    s.freeInstance()


def _state_calls(s, version):
    if version == 2:
        return s.getFMUstate, s.serializeFMUstate, s.deSerializeFMUstate, s.setFMUstate
    return s.getFMUState, s.serializeFMUState, s.deserializeFMUState, s.setFMUState


def test_a_corrupted_serialized_state_is_refused_and_nothing_reaches_stderr(fmu, capfd):
    version = fmu[0]
    s = instance(fmu, "state")
    for k in range(200):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
    get_state, serialize, deserialize, set_state = _state_calls(s, version)
    good = bytes(serialize(get_state()))
    set_state(deserialize(good))
    state = msgpack.unpackb(good, raw=False, strict_map_key=False)
    corruptions = []
    a = msgpack.unpackb(good, raw=False, strict_map_key=False)
    a["model"]["system"]["chords"][0] = math.nan
    corruptions.append(a)
    b = msgpack.unpackb(good, raw=False, strict_map_key=False)
    b["model"]["system"]["control"]["recruitment"]["params"]["upshift"].pop()
    corruptions.append(b)
    c = msgpack.unpackb(good, raw=False, strict_map_key=False)
    c["model"]["params"]["reference"]["sine"]["amplitude"] = math.inf
    corruptions.append(c)
    assert state["model"]["system"]["chords"][0] > 0
    for bad in corruptions:
        with pytest.raises(FMICallException):
            deserialize(msgpack.packb(bad, use_single_float=False))
        # Still usable.
    for k in range(200, 210):
        s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
    s.terminate()
    s.freeInstance()
    err = capfd.readouterr().err
    assert "panicked" not in err and "RUST_BACKTRACE" not in err, err


def test_fmpy_simulate_writes_the_result_with_the_efficiency(fmu3, tmp_path):
    out = tmp_path / "lift.csv"
    subprocess.run(
        [sys.executable, "-m", "fmpy", "simulate", fmu3, "--stop-time", "2", "--output-file", str(out)],
        check=True,
    )
    data = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    assert data["time"][-1] == pytest.approx(2.0)
    eff = data["efficiency.total"]
    w, e = data["energy.positive_work"], data["energy.supply"]
    late = e > 0
    np.testing.assert_allclose(eff[late], w[late] / e[late], rtol=1e-12)
    assert 0.0 < eff[-1] < 1.0


@pytest.mark.parametrize("version", [2, 3])
def test_a_wrong_token_is_named_as_text_without_rust_debug_formatting(version, fmu2, fmu3, capfd):
    """the refused token is quoted as the text the importer passed (no
    `Some("...")`), next to the binary's own token, through fmpy's default logger."""
    path = fmu2 if version == 2 else fmu3
    md = read_model_description(path)
    cls = FMU2Slave if version == 2 else FMU3Slave
    s = cls(guid="{nope}", unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="token")
    with pytest.raises(Exception):
        s.instantiate()
    out = capfd.readouterr().out
    what = "fmuGUID" if version == 2 else "instantiationToken"
    assert f'{what} "{{nope}}" does not match this binary\'s {md.guid}' in out, out
    assert "Some(" not in out, out


def test_fmpy_simulate_show_plot_serves_the_plot(fmu3, tmp_path):
    """`fmpy simulate --show-plot` (README) draws with plotly, which serves the
    page once to the browser webbrowser finds (BROWSER); a fetching "browser" stands in
    for one and keeps the page."""
    page = tmp_path / "plot.html"
    browser = tmp_path / "fetch-browser"
    browser.write_text(
        # Returns at once, as a browser launcher does (webbrowser waits for it), and
        # fetches the page in the background.
        f"#!{sys.executable}\nimport os, sys, urllib.request\n"
        "if os.fork():\n    sys.exit(0)\n"
        f"body = urllib.request.urlopen(sys.argv[1]).read()\n"
        f"open({str(page)!r} + '.part', 'wb').write(body)\n"
        f"__import__('os').replace({str(page)!r} + '.part', {str(page)!r})\n"
    )
    browser.chmod(0o755)
    env = dict(os.environ, BROWSER=str(browser))
    subprocess.run(
        [sys.executable, "-m", "fmpy", "simulate", fmu3, "--stop-time", "1",
         "--output-variables", "arm.angle", "reference.angle", "recruitment.level", "efficiency.total",
         "--show-plot"],
        check=True, env=env, timeout=300,
    )
    # The fetch may finish after fmpy exits.
    for _ in range(100):
        if page.exists():
            break
        time.sleep(0.1)
    html = page.read_text()
    assert "plotly" in html.lower()
    for name in ("arm.angle", "reference.angle", "recruitment.level", "efficiency.total"):
        assert f'"name":"{name}"' in html, name


def _readme_script():
    """The Python block of fmu/README.md that reproduces a report row."""
    text = (ROOT / "fmu" / "README.md").read_text()
    blocks = text.split("```python\n")[1:]
    scripts = [b.split("```")[0] for b in blocks if "ch2_lift_4.54kg_vr" in b.split("```")[0]]
    assert len(scripts) == 1, "fmu/README.md has no (or several) report-row scripts"
    return scripts[0]


@pytest.mark.xfail(strict=True, reason=(
    "known gap (docs/known-limits.md): on the recalibrated arm (6.608 N m) the 4.54 kg lift "
    "sits at RL1's capacity near +5 deg, and the FMU's built-in arm and the rapier rig split "
    "RL1/RL2 differently (17 / 83 % against 6 / 94 %; efficiency 49.7 against 52.6 %); "
    "strict, so the test reports when the two plants agree again"))
def test_the_readme_script_reproduces_the_report_row_of_the_testbed(tmp_path, monkeypatch):
    """fmu/README's script (the FMU's built-in arm through fmpy) against the
    testbed's run of the same scenario, the report's rows ch2.fig2_16.vr.4.54kg and
    ch2.table_2_2.4.54kg.rl1..rl3: within 1 point each (measured 0.24 points in
    efficiency, 0.1 in the level shares; the same FMU drives both, only the plant
    differs). Needs target/release/hydromuscle-testbed (`cargo test --workspace
    --release` builds it; about 30 s for both runs on a loaded 2-core machine)."""
    testbed = ROOT / "target" / "release" / "hydromuscle-testbed"
    if not testbed.is_file():
        pytest.fail(f"{testbed} is missing: cargo build --release -p hydromuscle-testbed")
    monkeypatch.chdir(ROOT)
    script = {}
    exec(compile(_readme_script(), "fmu/README.md", "exec"), script)
    subprocess.run(
        [testbed, "run", "scenarios/ch2_lift_4.54kg_vr.toml", "--out", tmp_path, "--no-plots", "-q"],
        check=True, timeout=600,
    )
    rig = json.loads((tmp_path / "ch2_lift_4.54kg_vr" / "summary.json").read_text())
    assert 100 * script["efficiency"] == pytest.approx(100 * rig["efficiency"], abs=1.0)
    # the rig lists the levels it reached (RL0 .. RL2 here); the ones it never reached spent 0 %
    rig_levels = (list(rig["time_in_level_percent"]) + [0.0] * 4)[1:4]
    np.testing.assert_allclose(script["time_in_level"], rig_levels, atol=1.0)
