#!/usr/bin/env python3
"""Runs every binary an archive carries, on its own platform, and compares it with the
Linux x86-64 one:

    .venv/bin/python tests/fmu/cross_platform.py ARCHIVE.fmu [ARCHIVE.fmu ...]

The host is tests/fmu/host/fmi_host.c, the same C source compiled for each platform:
gcc for Linux x86-64 (run directly), x86_64-w64-mingw32-gcc for Windows x86-64 (run
under Wine, wine64), aarch64-linux-gnu-gcc for Linux ARM64 (run under QEMU user mode,
qemu-aarch64 -L /usr/aarch64-linux-gnu). Each run is the archive's default experiment,
every output recorded at every communication point, then a state round trip (get/set
and serialize/deserialize at the middle step, the second half repeated bit for bit).

The archive is unpacked into a folder whose path has spaces ("Test User", "hydromuscle
fmu") under build/, not /tmp; under Wine into the prefix's C: drive, so the DLL gets a
Windows path and the resource location is file:///C:/... (FMI 2) or C:\\...\\ (FMI 3).

Agreement with Linux x86-64: the same number of steps, the same recruitment shifts at
the same steps (recruitment.level), the arm angle (arm.angle) within 1e-6 rad RMS, the
state round trip identical. Prints a table with the measured differences; exits 1 on a
disagreement or a platform it cannot run (scripts/setup.sh installs Wine and QEMU).

Wine 8.0 (Debian 12) has no bcryptprimitives.dll, which Rust's standard library
imports (ProcessPrng; Windows 10 and later have it): a test-only stand-in
(host/bcryptprimitives_standin.c) is built beside the host in the Wine folder. It is
never part of an archive.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path, PureWindowsPath

import fmpy
import numpy as np
from fmpy import read_model_description

HERE = Path(__file__).resolve().parent
HOST_C = HERE / "host" / "fmi_host.c"
STANDIN_C = HERE / "host" / "bcryptprimitives_standin.c"
HEADERS = Path(fmpy.__file__).parent / "c-code"
ARM_SYSROOT = "/usr/aarch64-linux-gnu"
ANGLE_RMS_LIMIT = 1e-6  # rad
WINE = shutil.which("wine64") or "/usr/lib/wine/wine64"

# FMI 3 platform tuple -> (FMI 2 folder, library extension, C compiler)
PLATFORMS = {
    "x86_64-linux": ("linux64", ".so", "gcc"),
    "x86_64-windows": ("win64", ".dll", "x86_64-w64-mingw32-gcc"),
    "aarch64-linux": ("aarch64-linux", ".so", "aarch64-linux-gnu-gcc"),
}
KIND = {"Real": "r", "Float64": "r", "Integer": "i", "Int32": "i", "Boolean": "b"}


class Unavailable(Exception):
    """A tool this machine lacks (scripts/setup.sh installs it)."""


def folder(tuple_, fmi_version):
    return PLATFORMS[tuple_][0] if fmi_version == 2 else tuple_


def carried(archive):
    """The platform tuples whose library the archive carries."""
    md = read_model_description(archive)
    v = 2 if md.fmiVersion.startswith("2") else 3
    ident = md.coSimulation.modelIdentifier
    names = set(zipfile.ZipFile(archive).namelist())
    return [t for t, (_, ext, _) in PLATFORMS.items() if f"binaries/{folder(t, v)}/{ident}{ext}" in names]


class Hosts:
    """The host compiled for each platform, and how to run it there."""

    def __init__(self, work):
        self.work = Path(work)
        self.exe = {}
        self.wineprefix = self.work / "wine prefix"
        self.wine_dir = None

    def _compile(self, tuple_):
        cc = PLATFORMS[tuple_][2]
        if shutil.which(cc) is None:
            raise Unavailable(f"{cc} is not installed")
        if tuple_ == "x86_64-windows":
            out = self._wine_folder() / "fmi_host.exe"
            cmd = [cc, "-O2", "-static", f"-I{HEADERS}", str(HOST_C), "-o", str(out)]
            subprocess.run(cmd, check=True)
            standin = [cc, "-O2", "-shared", "-o", str(out.parent / "bcryptprimitives.dll"), str(STANDIN_C), "-ladvapi32"]
            subprocess.run(standin, check=True)
        else:
            out = self.work / f"fmi_host-{tuple_}"
            subprocess.run([cc, "-O2", f"-I{HEADERS}", str(HOST_C), "-o", str(out), "-ldl"], check=True)
        return out

    def _wine_folder(self):
        """A fresh Wine prefix; the host's folder on its C: drive, with spaces."""
        if self.wine_dir is None:
            if not Path(WINE).exists():
                raise Unavailable("wine64 is not installed")
            self.wineprefix.mkdir(parents=True, exist_ok=True)
            subprocess.run([WINE, "wineboot", "-i"], env=self.wine_env(), check=True, capture_output=True)
            self.wine_dir = self.wineprefix / "drive_c" / "users" / "Test User" / "AppData" / "Local" / "Temp" / "hydromuscle fmu"
            self.wine_dir.mkdir(parents=True, exist_ok=True)
        return self.wine_dir

    def wine_env(self):
        env = dict(os.environ, WINEPREFIX=str(self.wineprefix), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
        return env

    def unpack_dir(self, tuple_, archive):
        """Where `archive` is unpacked for a run on `tuple_`."""
        if tuple_ == "x86_64-windows":
            return self._wine_folder() / Path(archive).stem
        return self.work / "Test User" / "hydromuscle fmu" / tuple_ / Path(archive).stem

    def command(self, tuple_, args):
        if tuple_ not in self.exe:
            self.exe[tuple_] = self._compile(tuple_)
        exe = str(self.exe[tuple_])
        if tuple_ == "x86_64-windows":
            return [WINE, exe] + args, self.wine_env()
        env = dict(os.environ, TMPDIR=str(self.work / "Test User" / "temp folder"))
        if tuple_ == "aarch64-linux":
            qemu = shutil.which("qemu-aarch64")
            if qemu is None:
                raise Unavailable("qemu-aarch64 (qemu-user) is not installed")
            return [qemu, "-L", ARM_SYSROOT, exe] + args, env
        return [exe] + args, env


def windows_path(path, prefix):
    """The C: drive path of a file inside the Wine prefix's drive_c."""
    rel = Path(path).relative_to(Path(prefix) / "drive_c")
    return str(PureWindowsPath("C:/", *rel.parts))


def run(hosts, archive, tuple_):
    """Runs the default experiment of `archive` with its `tuple_` binary; returns
    (variable names, rows as a float array, state lines)."""
    md = read_model_description(archive)
    v = 2 if md.fmiVersion.startswith("2") else 3
    ident = md.coSimulation.modelIdentifier
    unpacked = hosts.unpack_dir(tuple_, archive)
    shutil.rmtree(unpacked, ignore_errors=True)
    fmpy.extract(archive, unzipdir=str(unpacked))
    lib = unpacked / "binaries" / folder(tuple_, v) / f"{ident}{PLATFORMS[tuple_][1]}"
    resources = unpacked / "resources"
    if tuple_ == "x86_64-windows":
        lib_arg = windows_path(lib, hosts.wineprefix)
        win = windows_path(resources, hosts.wineprefix)
        # FMI 2: a file URI (file:///C:/users/Test%20User/...); FMI 3: the path, with its separator.
        res_arg = PureWindowsPath(win).as_uri() if v == 2 else win + "\\"
    else:
        lib_arg = str(lib)
        res_arg = resources.as_uri() if v == 2 else str(resources) + "/"
    outputs = [x for x in md.modelVariables if x.causality == "output" and x.type in KIND]
    exp = md.defaultExperiment
    args = [str(v), lib_arg, md.guid, res_arg, str(exp.stopTime), str(exp.stepSize)]
    args += [f"{x.valueReference}:{KIND[x.type]}" for x in outputs]
    cmd, env = hosts.command(tuple_, args)
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=str(Path(hosts.exe[tuple_]).parent))
    lines = p.stdout.splitlines()
    state = [line for line in lines if line.startswith("# state")]
    if p.returncode != 0 or len(state) != 2:
        raise RuntimeError(f"{tuple_} host failed (exit {p.returncode}): {p.stderr[-2000:]}{' '.join(state)}")
    data = [line.split(",") for line in lines[1:] if not line.startswith("#")]
    rows = np.array(data, dtype=float)
    return ["step", "time"] + [x.name for x in outputs], rows, state


def shift_steps(names, rows):
    """The steps at which recruitment.level changes (empty without that output)."""
    if "recruitment.level" not in names:
        return None
    level = rows[:, names.index("recruitment.level")]
    return [int(rows[k, 0]) for k in range(1, len(level)) if level[k] != level[k - 1]]


def compare(reference, other):
    """How `other` (names, rows, state) differs from `reference`: a dict of measures and
    a list of disagreements (empty when it agrees)."""
    names, a, _ = reference
    names_b, b, state = other
    problems = []
    out = {"steps": len(b) - 1}
    if names_b != names or a.shape != b.shape:
        problems.append(f"{len(b) - 1} steps / {len(names_b)} columns, reference {len(a) - 1} / {len(names)}")
        return out, problems
    if not np.array_equal(a[:, 0], b[:, 0]):
        problems.append("different communication points")
    sa, sb = shift_steps(names, a), shift_steps(names, b)
    out["shifts"] = None if sb is None else len(sb)
    if sa != sb:
        problems.append(f"recruitment shifts at steps {sb}, reference {sa}")
    if "arm.angle" in names:
        j = names.index("arm.angle")
        out["angle_rms"] = math.sqrt(float(np.mean(np.square(b[:, j] - a[:, j]))))
        if not out["angle_rms"] <= ANGLE_RMS_LIMIT:
            problems.append(f"arm angle differs by {out['angle_rms']:.3g} rad RMS (limit {ANGLE_RMS_LIMIT:g})")
    scale = np.maximum(np.max(np.abs(a[:, 2:]), axis=0), 1e-300)
    rel = np.max(np.abs(b[:, 2:] - a[:, 2:]), axis=0) / scale
    out["max_rel"] = float(np.max(rel)) if rel.size else 0.0
    out["worst"] = names[2 + int(np.argmax(rel))] if rel.size else ""
    bad_state = [s for s in state if not s.endswith(" 0 differ")]
    if bad_state:
        problems.append("; ".join(bad_state))
    out["state"] = "identical" if not bad_state else "DIFFERS"
    return out, problems


def check_archive(hosts, archive):
    """Runs every platform of `archive`; returns report lines and the number of failures."""
    name = Path(archive).name
    have = carried(archive)
    lines, failed = [], 0
    missing = [t for t in PLATFORMS if t not in have]
    if missing:
        lines.append(f"{name}: FAIL  no binary for {', '.join(missing)}")
        failed += 1
    if "x86_64-linux" not in have:
        return lines, failed
    reference = run(hosts, archive, "x86_64-linux")
    shifts = shift_steps(reference[0], reference[1])
    lines.append(
        f"{name}: x86_64-linux (reference): {len(reference[1]) - 1} steps, "
        f"{'no recruitment output' if shifts is None else f'{len(shifts)} shifts'}, state {reference[2][0][8:]}; {reference[2][1][8:]}"
    )
    for t in [t for t in have if t != "x86_64-linux"]:
        try:
            out, problems = compare(reference, run(hosts, archive, t))
        except (Unavailable, RuntimeError, subprocess.CalledProcessError) as e:
            out, problems = {}, [str(e)]
        angle = f", arm angle {out['angle_rms']:.3g} rad RMS" if "angle_rms" in out else ""
        detail = (
            f"{out.get('steps')} steps, shifts {'same' if out.get('shifts') is not None else 'n/a'}{angle}, "
            f"largest relative output difference {out.get('max_rel', float('nan')):.3g} ({out.get('worst', '')}), "
            f"state round trip {out.get('state', '?')}"
        )
        result = "FAIL" if problems else "PASS"
        failed += bool(problems)
        lines.append(f"  {t:<15} {result}  {detail}" + (f"  <- {'; '.join(problems)}" if problems else ""))
    return lines, failed


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("archives", nargs="+")
    args = ap.parse_args(argv)
    failed = 0
    # Not under /tmp: the runs must not depend on where the temporary folder is.
    base = HERE.parents[1] / "build"
    base.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="hydromuscle cross ", dir=base) as work:
        hosts = Hosts(work)
        for archive in args.archives:
            lines, f = check_archive(hosts, archive)
            print("\n".join(lines), flush=True)
            failed += f
    print(f"{failed} failed platform checks in {len(args.archives)} archives")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
