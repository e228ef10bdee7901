"""`fmpy simulate` of either archive with no options runs the faithful
configuration (the shipped scenarios': hardware gain set, the rig's tuning for the load),
whose recruitment shifts about twice per reference cycle as the thesis's (Fig 2.15 b: one
up, one down); at most 4 per cycle after the start-up ramp. (Before, the default ran the
simulated tuning: 173 shifts in 16 s.)"""
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import vr_by_name

RAMP = 4.0  # s, the start-up ramp (reference.startup_ramp)
PERIOD = 4.0  # s, the 1/4 Hz lift of sec 2.6


@pytest.mark.parametrize("which", ["fmu2", "fmu3"])
def test_default_experiment_shifts_at_most_4_times_per_cycle(which, request):
    fmu = request.getfixturevalue(which)
    md = read_model_description(fmu)
    names = vr_by_name(md)
    for key in ("recruitment.shift_count", "recruitment.level", "controller.gain_set"):
        assert key in names, key
    r = simulate_fmu(fmu)  # no options: the archive's default experiment
    t, n = r["time"], r["recruitment.shift_count"]
    assert t[-1] >= RAMP + 2 * PERIOD - 1e-9, t[-1]
    after = t >= RAMP
    shifts = float(n[after][-1] - n[after][0])
    cycles = (t[-1] - RAMP) / PERIOD
    per_cycle = shifts / cycles
    print(f"{which}: {shifts:.0f} shifts in {cycles:.1f} cycles after the ramp")
    assert per_cycle <= 4.0, per_cycle
    # it still recruits: the 4.54 kg lift uses RL1 and RL2 (Table 2.2: 27/73/0)
    lvl = r["recruitment.level"][after]
    assert lvl.min() == 1 and lvl.max() >= 2, (lvl.min(), lvl.max())
    assert per_cycle >= 1.0, per_cycle
    # the default is the hardware gain set (controller.gain_set = 1)
    start = {v.name: v.start for v in md.modelVariables}
    assert str(start["controller.gain_set"]) == "1", start["controller.gain_set"]
    assert str(start["controller.gain_source"]) == "1", start["controller.gain_source"]
