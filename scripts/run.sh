#!/usr/bin/env bash
# The project's main command (README).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo run --release --locked -p hydromuscle-models --example chapter1
