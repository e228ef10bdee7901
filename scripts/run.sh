#!/usr/bin/env bash
# The project's main command (README).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo run --release --locked -p hydromuscle-models --example chapter1
# The FMUs, and the default experiment (closed-loop lift, built-in arm) run by fmpy.
./scripts/build-fmu.sh
mkdir -p run
.venv/bin/python tests/fmu/run_default.py build/fmu/HydraulicMuscleBundle-fmi2.fmu run/fmu-default-fmi2.csv
