#!/usr/bin/env bash
# The project's test command (README): installs what the tests need, then runs
# every Rust test and the importer tests under tests/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo test --workspace --locked --release
