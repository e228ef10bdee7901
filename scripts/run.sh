#!/usr/bin/env bash
# The project's main command (README).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
# The FMUs, and their default experiment (closed-loop lift on the built-in arm) run by
# fmpy: results in run/fmu-default-fmi2.csv.
./scripts/build-fmu.sh
mkdir -p run
.venv/bin/python tests/fmu/run_default.py build/fmu/HydraulicMuscleBundle-fmi2.fmu run/fmu-default-fmi2.csv
cargo run --release --locked -p hydromuscle-models --example chapter1
