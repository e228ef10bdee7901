#!/usr/bin/env bash
# Installs what building and testing need on a fresh machine of this kind
# (Rust, gcc, Python 3.11 and pip are there already). Idempotent, and quick when
# everything is already in place.
#  - Debian: libclang-dev (bindgen in fmi-sys, under the `fmi` importer crate the FMU
#    and testbed tests use); nasm (openh264's assembly, 2-3x faster encoding); ffmpeg
#    (ffprobe/ffmpeg check the MP4 files in the renderer's tests); the cross linkers of the
#    FMU library's other platforms (gcc-mingw-w64-x86-64: Windows x86-64;
#    gcc-aarch64-linux-gnu with libc6-dev-arm64-cross: Linux ARM64) and what runs those
#    binaries in the tests (wine64; qemu-user: qemu-aarch64), docs/platforms.md.
#  - Rust: the targets x86_64-pc-windows-gnu and aarch64-unknown-linux-gnu (rustup).
#  - Python: .venv with the FMI tools pinned in tests/requirements.txt (fmpy,
#    fmu-manipulation-toolbox, libcosimpy, pytest), then the design-study engine
#    sweep/ (`hydromuscle-sweep`: dask, distributed, pyarrow, matplotlib, tqdm pinned in
#    sweep/requirements.txt), installed editable so the repository's code is what runs;
#    then the Rerun recording writer recording/ (`python -m hydromuscle_recording`, on
#    rerun-sdk pinned in recording/requirements.txt, which ships the native and web
#    viewer `rerun`), editable too.
#  - Debian: chromium (the headless browser test of the web viewer,
#    tests/recording/test_web_viewer.py).
#  - Rust: every crate Cargo.lock names (`cargo fetch --locked`, all workspace members
#    and targets), so no later step depends on what an earlier build happened to
#    download.
set -euo pipefail
cd "$(dirname "$0")/.."

debs=(libclang-dev nasm ffmpeg gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu libc6-dev-arm64-cross wine64 qemu-user chromium)
missing=()
for p in "${debs[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
if [ ${#missing[@]} -gt 0 ]; then
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    echo "setup: installing Debian packages: ${missing[*]}"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -x .venv/bin/python ] || ! cmp -s tests/requirements.txt .venv/requirements.installed; then
    echo "setup: creating .venv from tests/requirements.txt"
    python3 -m venv .venv
    .venv/bin/pip install -q -r tests/requirements.txt
    cp tests/requirements.txt .venv/requirements.installed
fi
if ! cmp -s sweep/requirements.txt .venv/sweep-requirements.installed || [ ! -x .venv/bin/hydromuscle-sweep ]; then
    echo "setup: installing sweep/ (hydromuscle-sweep) and sweep/requirements.txt into .venv"
    .venv/bin/pip install -q -r sweep/requirements.txt
    .venv/bin/pip install -q --no-deps -e sweep
    cp sweep/requirements.txt .venv/sweep-requirements.installed
fi
if ! cmp -s recording/requirements.txt .venv/recording-requirements.installed \
    || ! .venv/bin/python -c "import hydromuscle_recording" 2> /dev/null; then
    echo "setup: installing recording/ (the Rerun recording writer) and recording/requirements.txt into .venv"
    .venv/bin/python -m pip install -q -r recording/requirements.txt
    .venv/bin/python -m pip install -q --no-deps -e recording
    cp recording/requirements.txt .venv/recording-requirements.installed
fi
# the Rerun SDK and viewer send anonymous usage data unless told not to: off for this
# machine's user (scripts and the testbed also set RERUN_ANALYTICS=0 on every call)
RERUN_ANALYTICS=0 .venv/bin/rerun analytics disable > /dev/null 2>&1 || true
rust_targets=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu)
if command -v rustup > /dev/null; then
    installed="$(rustup target list --installed)"
    for t in "${rust_targets[@]}"; do
        if ! grep -qx "$t" <<< "$installed"; then
            echo "setup: adding the Rust target $t"
            rustup target add "$t"
        fi
    done
else
    echo "setup: no rustup: install the Rust targets ${rust_targets[*]} with your Rust (scripts/build-fmu.sh needs them)" >&2
fi
echo "setup: fetching the crates Cargo.lock names"
cargo fetch --locked
echo "setup: ok"
