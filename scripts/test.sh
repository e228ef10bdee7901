#!/usr/bin/env bash
# The project's test command (README): installs what the tests need, builds the FMUs,
# then runs every Rust test, the testbed's end-to-end runs through the archives, and
# the importer tests under tests/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build-fmu.sh
cargo test --workspace --locked --release
# End-to-end: the rapier rig co-simulating the packaged archives (need build/fmu/).
HYDROMUSCLE_FMU_DIR="$PWD/build/fmu" cargo test --workspace --locked --release --test fmu_end_to_end -- --ignored
# The reduced reproduction report through the archive, against report/expected_rows.txt
# (fails when a row leaves its band or changes kind; prints the rows that entered it).
HYDROMUSCLE_FMU_DIR="$PWD/build/fmu" cargo test --locked --release -p hydromuscle-report --test reduced_report -- --ignored
.venv/bin/python -m pytest tests -q
