"""Every archive carries Linux x86-64, Windows x86-64 and Linux ARM64 binaries in the
folders its FMI version prescribes, says so in its documentation, and the binaries are
fit to ship: the DLL exports the FMI functions and imports system DLLs only (libgcc and
winpthread linked in), the ARM64 library needs only the C runtime. Running them (Wine,
QEMU) against the Linux x86-64 binary is cross_platform.py, which scripts/test.sh runs
on every archive; here its comparison is shown to catch a difference."""
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from conftest import BUILD, ROOT

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import cross_platform  # noqa: E402
from validate_dynamic import binary_platform, headers_functions  # noqa: E402

ARCHIVES = sorted(BUILD.glob("*-fmi[23].fmu"))
MODELS = ("HydraulicMuscleBundle", "MuscleArm", "RecruitmentController")
# What a Windows DLL may import: the system's DLLs (the API sets are Windows' own).
SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll",
               "advapi32.dll", "ucrtbase.dll"}
# What the ARM64 library may need: glibc and the GCC runtime every glibc system has.
ARM_NEEDED = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-aarch64.so.1", "libdl.so.2", "libpthread.so.0"}


def test_all_six_archives_carry_the_three_platforms():
    assert len(ARCHIVES) == 6, ARCHIVES
    for a in ARCHIVES:
        assert cross_platform.carried(str(a)) == list(cross_platform.PLATFORMS), a.name


@pytest.mark.parametrize("archive", ARCHIVES, ids=lambda p: p.name)
def test_binaries_are_built_for_their_folder_and_documented(archive):
    version = 2 if archive.name.endswith("-fmi2.fmu") else 3
    model = archive.name.rsplit("-", 1)[0]
    with zipfile.ZipFile(archive) as z:
        index = z.read("documentation/index.html").decode()
        for t, (_, ext, _) in cross_platform.PLATFORMS.items():
            name = f"binaries/{cross_platform.folder(t, version)}/{model}{ext}"
            assert binary_platform(z.read(name)[:4096]) == t, name
            assert f"<code>{name}</code>" in index, name
    assert "Incomplete archive" not in index


def _header_names(version):
    text = (Path(fmpy.__file__).parent / "c-code" / f"fmi{version}Functions.h").read_text()
    return set(re.findall(rf"#define (fmi{version}\w+)\s+fmi{version}FullName", text))


def _extract(archive, member, folder):
    folder.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(archive) as z:
        out = folder / Path(member).name
        out.write_bytes(z.read(member))
    return out


@pytest.mark.parametrize("model", MODELS)
def test_windows_dll_exports_the_fmi_functions_and_imports_system_dlls_only(model, tmp_path):
    objdump = shutil.which("x86_64-w64-mingw32-objdump")
    assert objdump, "x86_64-w64-mingw32-objdump missing: run scripts/setup.sh"
    dll = _extract(BUILD / f"{model}-fmi3.fmu", f"binaries/x86_64-windows/{model}.dll", tmp_path)
    text = subprocess.run([objdump, "-p", str(dll)], check=True, capture_output=True, text=True).stdout
    table = text.split("[Ordinal/Name Pointer] Table", 1)[1].split("\n\n", 1)[0]
    exports = set(re.findall(r"\]\s+(\w+)", table))
    needed = set(headers_functions(2)) | set(headers_functions(3))
    assert needed <= exports, sorted(needed - exports)
    assert exports <= _header_names(2) | _header_names(3), sorted(exports - _header_names(2) - _header_names(3))
    imports = {m.lower() for m in re.findall(r"DLL Name: (\S+)", text)}
    foreign = {m for m in imports if m not in SYSTEM_DLLS and not m.startswith("api-ms-win-")}
    assert not foreign, f"{dll.name} needs {sorted(foreign)} beside the system DLLs"
    # the same DLL in both versions' archives
    other = _extract(BUILD / f"{model}-fmi2.fmu", f"binaries/win64/{model}.dll", tmp_path / "fmi2")
    assert other.read_bytes() == dll.read_bytes()


@pytest.mark.parametrize("model", MODELS)
def test_arm_library_exports_the_fmi_functions_and_needs_the_c_runtime_only(model, tmp_path):
    readelf = shutil.which("aarch64-linux-gnu-readelf")
    assert readelf, "aarch64-linux-gnu-readelf missing: run scripts/setup.sh"
    so = _extract(BUILD / f"{model}-fmi2.fmu", f"binaries/aarch64-linux/{model}.so", tmp_path)
    dynamic = subprocess.run([readelf, "-d", str(so)], check=True, capture_output=True, text=True).stdout
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", dynamic))
    assert needed <= ARM_NEEDED, sorted(needed - ARM_NEEDED)
    syms = subprocess.run([readelf, "--dyn-syms", "-W", str(so)], check=True, capture_output=True, text=True).stdout
    defined = {line.split()[-1] for line in syms.splitlines() if " FUNC " in line and " UND " not in line}
    want = set(headers_functions(2)) | set(headers_functions(3))
    assert want <= defined, sorted(want - defined)


def _run(steps, level_at, angle_offset=0.0, state_differ=0):
    names = ["step", "time", "arm.angle", "recruitment.level"]
    k = np.arange(steps + 1, dtype=float)
    rows = np.column_stack([k, k * 1e-3, np.sin(k * 1e-3) + angle_offset, (k >= level_at).astype(float) + 1])
    return names, rows, [f"# state get/set: 5 steps from step 5, {state_differ} differ", "# state serialized: 5 steps from step 5, 0 differ"]


def test_the_comparison_catches_each_kind_of_difference():
    ref = _run(10, 4)
    out, problems = cross_platform.compare(ref, _run(10, 4, angle_offset=1e-9))
    assert problems == [] and out["shifts"] == 1 and 0 < out["angle_rms"] < 1e-8, (out, problems)
    assert "steps" in cross_platform.compare(ref, _run(11, 4))[1][0]
    assert "recruitment shifts" in cross_platform.compare(ref, _run(10, 5))[1][0]
    assert "arm angle" in cross_platform.compare(ref, _run(10, 4, angle_offset=2e-6))[1][0]
    assert "1 differ" in cross_platform.compare(ref, _run(10, 4, state_differ=1))[1][0]


def test_a_linux_only_build_is_marked_incomplete(tmp_path):
    target = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")  # as scripts/build-fmu.sh
    packager = target / "release" / "hydromuscle-fmu-package"
    lib = target / "release" / "libhydromuscle_fmu-stripped.so"
    metadata = target / "hydromuscle-fmu-metadata.json"
    assert packager.is_file() and lib.is_file() and metadata.is_file(), "run scripts/build-fmu.sh first"
    p = subprocess.run([str(packager), "--lib", f"x86_64-linux={lib}", "--out", str(tmp_path), "--metadata", str(metadata)],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    assert "INCOMPLETE archives: no binary for Windows x86-64, Linux ARM64" in p.stderr, p.stderr
    for a in sorted(tmp_path.glob("*.fmu")):
        index = zipfile.ZipFile(a).read("documentation/index.html").decode()
        assert "Incomplete archive: no binary for Windows x86-64, Linux ARM64." in index, a.name
        assert cross_platform.carried(str(a)) == ["x86_64-linux"]
