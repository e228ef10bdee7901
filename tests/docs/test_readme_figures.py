"""The README quotes the default lift's figures (tracking error, peak angle, amplitude
ratio, phase lag, efficiency): each is checked here against what the testbed prints for
that run, so the text cannot drift from the code. The run takes about a second through
the FMI 3 archive (scripts/test.sh builds the archives and the testbed first)."""
import json
import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TESTBED = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "hydromuscle-testbed"
SCENARIO = ROOT / "scenarios" / "ch2_lift_4.54kg_vr.toml"


def readme_paragraph():
    text = (ROOT / "README.md").read_text()
    m = re.search(r"What the lift shows:(.*?)\n\n", text, re.S)
    assert m, "README.md has no 'What the lift shows' paragraph"
    return " ".join(m.group(1).split())


def quoted(paragraph, pattern):
    m = re.search(pattern, paragraph)
    assert m, f"README's lift paragraph does not match {pattern!r}: {paragraph}"
    return float(m.group(1))


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    if not TESTBED.is_file():
        pytest.fail(f"{TESTBED} is missing: cargo build --release -p hydromuscle-testbed")
    out = tmp_path_factory.mktemp("lift")
    subprocess.run(
        [str(TESTBED), "run", str(SCENARIO), "--out", str(out), "--no-plots"],
        cwd=ROOT, check=True, capture_output=True,
    )
    return json.loads((out / "ch2_lift_4.54kg_vr" / "summary.json").read_text())


def test_the_readme_quotes_the_default_lifts_figures_as_the_run_prints_them(summary):
    p = readme_paragraph()
    sine = summary["sine_response"]
    checks = [
        (r"([\d.]+) deg RMS tracking error", summary["rms_tracking_error_deg"], 1),
        (r"peaks at \+([\d.]+) deg", summary["angle_range_deg"][1], 1),
        (r"amplitude ratio ([\d.]+)", sine["amplitude_ratio"], 2),
        (r"phase lag ([\d.]+) deg", sine["phase_lag_deg"], 0),
        (r"lift efficiency ([\d.]+) %", 100 * summary["efficiency"], 1),
    ]
    for pattern, value, digits in checks:
        assert quoted(p, pattern) == round(value, digits), (pattern, value)
    assert quoted(p, r"over (\d+)-28 s") == summary["measure_from"]
