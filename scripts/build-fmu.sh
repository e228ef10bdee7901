#!/usr/bin/env bash
# Builds the FMU library (release) and packages the archives of its three models into
# build/fmu/ (HydraulicMuscleBundle, MuscleArm, RecruitmentController; -fmi2.fmu and
# -fmi3.fmu each), then the system ssp/HydraulicArm.ssp (the FMI 2 archives wired by
# SSP 1.0). The licence texts come from `cargo metadata` (locked; it downloads any
# crate of the workspace that is not in the registry yet, so this script runs on its own). The archives carry the library without its debug
# information (`strip --strip-debug`, symbols kept for profilers): the release profile's
# `debug = 1` makes it 29.6 MB, and importers unzip the whole binary on every load
# (fmpy's simulate_fmu on every call: 0.07 s of a 60 s run's 0.6 s).
#
# Every archive carries three platforms (docs/platforms.md): Linux x86-64 (this build),
# Windows x86-64 (Rust target x86_64-pc-windows-gnu, linked by Debian's MinGW-w64) and
# Linux ARM64 (aarch64-unknown-linux-gnu, Debian's aarch64 cross gcc), both cross-built
# with the `cross` profile (release code, no debug information; .cargo/config.toml names
# the linkers). scripts/setup.sh installs the targets and the linkers. A machine that
# cannot build one stops here with a message; HYDROMUSCLE_FMU_PLATFORMS="x86_64-linux"
# (a list of FMI 3 platform tuples) builds fewer knowingly, and the archives then say in
# documentation/index.html that they are incomplete (the packager warns too).
set -euo pipefail
cd "$(dirname "$0")/.."
platforms="${HYDROMUSCLE_FMU_PLATFORMS:-x86_64-linux x86_64-windows aarch64-linux}"
target="${CARGO_TARGET_DIR:-target}"

# The cross target of each platform: Rust target, linker, library file name.
cross_target() {
    case "$1" in
        x86_64-windows) echo "x86_64-pc-windows-gnu x86_64-w64-mingw32-gcc hydromuscle_fmu.dll" ;;
        aarch64-linux) echo "aarch64-unknown-linux-gnu aarch64-linux-gnu-gcc libhydromuscle_fmu.so" ;;
        *) echo "build-fmu: unknown platform \`$1\` (known: x86_64-linux x86_64-windows aarch64-linux)" >&2; return 1 ;;
    esac
}

# Says why platform $1 cannot be built here (empty when it can).
cannot_build() {
    local triple linker
    read -r triple linker _ < <(cross_target "$1")
    if command -v rustup > /dev/null && ! rustup target list --installed | grep -qx "$triple"; then
        echo "the Rust target $triple is not installed (rustup target add $triple)"
    elif ! command -v "$linker" > /dev/null; then
        echo "the linker $linker is not installed"
    fi
}

libs=()
for p in $platforms; do
    [ "$p" = x86_64-linux ] && continue
    cross_target "$p" > /dev/null
    why="$(cannot_build "$p")"
    if [ -n "$why" ]; then
        echo "build-fmu: cannot build the $p library: $why." >&2
        echo "build-fmu: run ./scripts/setup.sh, or build the archives without it knowingly:" >&2
        echo "build-fmu:   HYDROMUSCLE_FMU_PLATFORMS=\"x86_64-linux\" ./scripts/build-fmu.sh (they then say they are incomplete)" >&2
        exit 1
    fi
done

cargo build --release --locked -p hydromuscle-fmu
cargo metadata --format-version 1 --locked --filter-platform x86_64-unknown-linux-gnu \
    > "$target/hydromuscle-fmu-metadata.json"
strip --strip-debug -o "$target/release/libhydromuscle_fmu-stripped.so" "$target/release/libhydromuscle_fmu.so"
libs+=(--lib "x86_64-linux=$target/release/libhydromuscle_fmu-stripped.so")
for p in $platforms; do
    [ "$p" = x86_64-linux ] && continue
    read -r triple _ file < <(cross_target "$p")
    start=$SECONDS
    cargo build --profile cross --locked -p hydromuscle-fmu --lib --target "$triple"
    echo "build-fmu: $p library ($triple) built in $((SECONDS - start)) s"
    libs+=(--lib "$p=$target/$triple/cross/$file")
done
"$target/release/hydromuscle-fmu-package" "${libs[@]}" --out build/fmu \
    --metadata "$target/hydromuscle-fmu-metadata.json" --tested-with tests/requirements.txt
"$target/release/hydromuscle-fmu-ssp" --fmu-dir build/fmu --out ssp/HydraulicArm.ssp
