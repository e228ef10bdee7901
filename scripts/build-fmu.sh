#!/usr/bin/env bash
# Builds the FMU library (release) and packages the archives of its three models into
# build/fmu/ (HydraulicMuscleBundle, MuscleArm, RecruitmentController; -fmi2.fmu and
# -fmi3.fmu each), then the system ssp/HydraulicArm.ssp (the FMI 2 archives wired by
# SSP 1.0). The licence texts come from `cargo metadata` (locked; it downloads any
# crate of the workspace that is not in the registry yet, so this script runs on its own). The archives carry the library without its debug
# information (`strip --strip-debug`, symbols kept for profilers): the release profile's
# `debug = 1` makes it 29.6 MB, and importers unzip the whole binary on every load
# (fmpy's simulate_fmu on every call: 0.07 s of a 60 s run's 0.6 s).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked -p hydromuscle-fmu
target="${CARGO_TARGET_DIR:-target}"
cargo metadata --format-version 1 --locked --filter-platform x86_64-unknown-linux-gnu \
    > "$target/hydromuscle-fmu-metadata.json"
strip --strip-debug -o "$target/release/libhydromuscle_fmu-stripped.so" "$target/release/libhydromuscle_fmu.so"
"$target/release/hydromuscle-fmu-package" --lib "$target/release/libhydromuscle_fmu-stripped.so" --out build/fmu \
    --metadata "$target/hydromuscle-fmu-metadata.json" --tested-with tests/requirements.txt
"$target/release/hydromuscle-fmu-ssp" --fmu-dir build/fmu --out ssp/HydraulicArm.ssp
