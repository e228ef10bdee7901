#!/usr/bin/env bash
# The project's test command (README): installs what the tests need, builds the FMUs,
# then runs every Rust test, the testbed's end-to-end runs through the archives, and
# the dynamic validation of every archive, every archive's Windows and ARM64 binaries
# run under Wine and QEMU against the Linux one, and the importer tests under tests/
# (fmpy, fmutool, libcosim, the SSP system, the Rerun recordings: tests/recording/ reads
# the 4.54 kg lift's recording back and opens the served web viewer in headless
# Chromium, screenshots in target/tmp/web-viewer/; testbed/tests/rerun_recording.rs,
# in the workspace's tests, compares the fibers' line strips with the frame log's shapes).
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
# Dynamic validation of every archive (a report table; fails on any failed check).
.venv/bin/python tests/fmu/validate_dynamic.py build/fmu/*.fmu
# Every binary run on its own platform: the Windows DLL under Wine, the Linux ARM64
# library under QEMU user mode, by the project's C host built for each, against the Linux
# x86-64 binary (default experiment and state round trip of all six archives; a table;
# fails on a disagreement or a platform it cannot run).
.venv/bin/python tests/fmu/cross_platform.py build/fmu/*.fmu
.venv/bin/python -m pytest tests -q
