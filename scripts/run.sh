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
# The default scenario in the rapier rig through the FMI 3 archive (chapter 2 lift, 4.54 kg,
# variable recruitment), rendered while it runs: run/ch2_lift_4.54kg_vr/ holds the
# timeseries, the summary, plots, frames.csv, video.mp4 (1280x720, 30 fps, FXAA, on a
# render thread beside the physics; --aa msaa4 looks a little smoother and is several
# times dearer on llvmpipe: docs/benchmarks.md), a PNG every 3 s and the Rerun recording
# recording.rrd (--rerun; it prints the command that opens it).
cargo run --release --locked -p hydromuscle-testbed -- run scenarios/ch2_lift_4.54kg_vr.toml \
  --out run --video run/ch2_lift_4.54kg_vr/video.mp4 --png-every 3 --aa fxaa --rerun
# The efficiency-tracking trade-off on Dask, reduced: 85 FMU cases of
# studies/recruitment_tradeoff_reduced.toml on a LocalCluster (one worker per core):
# run/tradeoff/results.parquet, figures/tradeoff.png and the report fragment. --resume:
# a rerun only completes the table.
.venv/bin/hydromuscle-sweep run studies/recruitment_tradeoff_reduced.toml --out run/tradeoff --resume --plot
# The reproduction report: every experiment of the thesis rerun, its numbers beside
# ours: run/report/REPORT.md with figures/ and the run folders (its 47 scenario runs),
# with the trade-off section from the reduced study above (without --sweep-from the full report runs the full 1710-case
# study, studies/recruitment_tradeoff.toml).
cargo run --release --locked -p hydromuscle-report -- --out run/report --sweep-from run/tradeoff
