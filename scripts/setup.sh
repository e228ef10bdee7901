#!/usr/bin/env bash
# Installs what building and testing need on a fresh machine of this kind
# (Rust, gcc, Python 3.11 and pip are there already). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "setup: nothing beyond the Rust toolchain is needed yet"
