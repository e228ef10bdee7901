"""The metrics the FMU integrates over its window (``metrics.*``, read after a few long
``doStep`` calls) equal those of the per-step loop (one ``doStep`` per 1 ms step, the
metrics computed from the recorded trace), within 1e-9 relative, on cases of the
reduced recruitment study (every metric it asks for). The sums differ in their order
only (numpy's pairwise sum against the FMU's running sum; observed differences are about
1e-13 relative). HYDROMUSCLE_WINDOW_ALL_CASES=1 compares all 85 cases (about a minute
on two cores); by default 6 of them: the SEM and VR with 3 and 6 units at light and
heavy loads.
"""
import math
import os

import fmpy
import pytest

from hydromuscle_sweep.fmu_case import FmuSession, spec_of
from hydromuscle_sweep.study import Study

from conftest import FMU2, ROOT

REL = 1e-9


def _close(a, b):
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, int) and isinstance(b, int):
        return a == b
    return math.isclose(a, b, rel_tol=REL, abs_tol=1e-300)


def _cases(s):
    if os.environ.get("HYDROMUSCLE_WINDOW_ALL_CASES") == "1":
        return s.cases
    pick = []
    for c in s.cases:
        v = c.values
        key = (c.group, v.get("bundle.units"), v.get("arm.load_mass"))
        if c.group == "SEM" and v.get("arm.load_mass") in (0.0, 9.07):
            pick.append(c)
        elif c.group == "VR" and key[2] in (2.27, 9.07) and v.get("recruitment.upshift_fraction") == 0.9 and v.get("recruitment.post_downshift_fraction") == 0.8:
            pick.append(c)
    return pick


@pytest.mark.parametrize("archive", ["fmi2", "fmi3"])
def test_window_metrics_equal_the_per_step_loop(fmu2, archive, tmp_path):
    s = Study(ROOT / "studies" / "recruitment_tradeoff_reduced.toml")
    path = FMU2 if archive == "fmi2" else FMU2.with_name("HydraulicMuscleBundle-fmi3.fmu")
    from hydromuscle_sweep.archive import Archive

    a = Archive(str(path))
    d = fmpy.extract(str(path), unzipdir=str(tmp_path / "x"))
    sess = FmuSession(d, spec_of(a))
    cases = _cases(s)
    if os.environ.get("HYDROMUSCLE_WINDOW_ALL_CASES") != "1":
        assert len(cases) == 6
        if archive == "fmi3":
            cases = cases[:2]
    worst = 0.0
    try:
        for c in cases:
            args = (c.values, s.stop_time, s.step, s.measure_from, set(s.metrics), s.timeout)
            looped = sess.run(*args, per_step=True)
            windowed = sess.run(*args)
            assert looped.keys() == windowed.keys()
            for k in looped:
                assert _close(looped[k], windowed[k]), f"{c.key} {k}: per step {looped[k]!r}, window {windowed[k]!r}"
                if isinstance(looped[k], float) and looped[k] != 0.0:
                    worst = max(worst, abs(windowed[k] - looped[k]) / abs(looped[k]))
    finally:
        sess.close()
    print(f"{len(cases)} cases ({archive}): largest relative difference {worst:.3g}")
