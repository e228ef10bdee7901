"""Shared fixtures: the archives built by scripts/build-fmu.sh (scripts/test.sh builds
them before running pytest)."""
import io
import math
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "build" / "fmu"


def _archive(version):
    p = BUILD / f"HydraulicMuscleBundle-fmi{version}.fmu"
    if not p.is_file():
        pytest.fail(f"{p} is missing: run scripts/build-fmu.sh first")
    return str(p)


@pytest.fixture(scope="session")
def fmu2():
    return _archive(2)


@pytest.fixture(scope="session")
def fmu3():
    return _archive(3)


def reference_results(fmu):
    """The reference results the Rust packager stored in the archive."""
    with zipfile.ZipFile(fmu) as z:
        text = z.read("documentation/reference_results.csv").decode()
    return np.genfromtxt(io.StringIO(text), delimiter=",", names=True, deletechars="")


def vr_by_name(md):
    return {v.name: v.valueReference for v in md.modelVariables}


def rms(x):
    return math.sqrt(float(np.mean(np.square(x))))
