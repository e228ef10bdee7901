#!/usr/bin/env bash
# The project's test command (README): installs what the tests need, builds the FMUs,
# then runs every Rust test and the importer tests under tests/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build-fmu.sh
cargo test --workspace --locked --release
.venv/bin/python -m pytest tests -q
