#!/usr/bin/env bash
# Builds the FMU library (release) and packages HydraulicMuscleBundle-fmi2.fmu and
# HydraulicMuscleBundle-fmi3.fmu into build/fmu/.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked -p hydromuscle-fmu
target="${CARGO_TARGET_DIR:-target}"
"$target/release/hydromuscle-fmu-package" --lib "$target/release/libhydromuscle_fmu.so" --out build/fmu
