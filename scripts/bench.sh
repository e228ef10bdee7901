#!/usr/bin/env bash
# The testbed's speed beside MuJoCo's for a comparable arm, on this machine:
#  - `hydromuscle-testbed bench`: the rapier rig, six fibers, buckled shapes, one core,
#    with constant tensions and with the HydraulicMuscleBundle FMU driving it (FMI 3),
#    each with the default analytic yoke and with `--yoke joint` (the loop-closing joint),
#    and with `--elbow impulse` (the elbow an impulse joint; an option, rig/elbow.rs);
#  - `hydromuscle-testbed bench --scenario`: a whole `run` (rig, FMU, measurements,
#    timeseries.csv, frames.csv; no plots) per step;
#  - `bench/mujoco_arm.py`: the arm in MJCF with six spatial tendons, timed mj_step.
# mujoco comes from PyPI into .venv (bench/requirements.txt). A benchmark, not a CI test:
# wall-clock figures depend on the machine's load, so both print CPU time as well.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
if ! cmp -s bench/requirements.txt .venv/bench-requirements.installed; then
    echo "bench: installing bench/requirements.txt into .venv"
    .venv/bin/pip install -q -r bench/requirements.txt
    cp bench/requirements.txt .venv/bench-requirements.installed
fi

steps="${1:-20000}"
scenario="${BENCH_SCENARIO:-scenarios/ch2_lift_4.54kg_vr.toml}"
cargo build --release -q -p hydromuscle-testbed --bin hydromuscle-testbed
target="${CARGO_TARGET_DIR:-target}"
fmu="${HYDROMUSCLE_FMU_DIR:-build/fmu}/HydraulicMuscleBundle-fmi3.fmu"
if [ ! -f "$fmu" ]; then
    ./scripts/build-fmu.sh
fi
tb="$target/release/hydromuscle-testbed"
echo "== load: $(uptime)"
echo "== rapier testbed, constant tensions (hydromuscle-testbed bench --steps $steps)"
rust_out="$("$tb" bench --steps "$steps")"
echo "$rust_out"
echo
echo "== rapier testbed, the FMU driving it (bench --fmu $fmu --steps $steps)"
fmu_out="$("$tb" bench --fmu "$fmu" --steps "$steps")"
echo "$fmu_out"
echo
echo "== the same two with the yoke as a loop-closing joint (bench --yoke joint)"
joint_out="$("$tb" bench --steps "$steps" --yoke joint)"
echo "$joint_out"
joint_fmu_out="$("$tb" bench --fmu "$fmu" --steps "$steps" --yoke joint)"
echo "$joint_fmu_out"
echo
echo "== the elbow as an impulse joint (bench --elbow impulse; not the default: rig/elbow.rs)"
impulse_out="$("$tb" bench --steps "$steps" --elbow impulse)"
echo "$impulse_out"
impulse_fmu_out="$("$tb" bench --fmu "$fmu" --steps "$steps" --elbow impulse)"
echo "$impulse_fmu_out"
echo
echo "== the whole run loop (bench --scenario $scenario)"
run_out="$("$tb" bench --scenario "$scenario")"
echo "$run_out"
echo
echo "== MuJoCo (bench/mujoco_arm.py --steps $steps)"
mj_out="$(.venv/bin/python bench/mujoco_arm.py --steps "$steps")"
echo "$mj_out"
echo
# the first figure (us, wall) after the label
us() { grep "^$1" <<<"$2" | head -1 | sed 's/^[^:]*: *//' | awk '{print $1}'; }
mj="$(us 'mj_step (nstep' "$mj_out")"
row() { # label, figure line
    local v ratio
    v="$(grep "^$2" <<<"$3" | head -1 | sed 's/^[^:]*: *//')"
    ratio="$(awk -v a="$(awk '{print $1}' <<<"$v")" -v b="$mj" 'BEGIN { if (b > 0) printf "%.2fx MuJoCo", a / b }')"
    printf '%-44s %s  [%s]\n' "$1" "$v" "$ratio"
}
echo "== side by side (us per 1 ms step, one core; ratio to mj_step in this run)"
row "testbed, constant tensions:" 'driver + physics' "$rust_out"
row "testbed, + shapes per 30 fps frame:" '+ shapes per 30 fps' "$rust_out"
row "testbed, + shapes every step:" '+ shapes every step' "$rust_out"
row "testbed, FMU driving the rig:" 'driver + physics' "$fmu_out"
row "testbed, FMU + shapes per 30 fps frame:" '+ shapes per 30 fps' "$fmu_out"
row "testbed, yoke joint, constant tensions:" 'driver + physics' "$joint_out"
row "testbed, yoke joint, FMU driving it:" 'driver + physics' "$joint_fmu_out"
row "testbed, impulse elbow, constant tensions:" 'driver + physics' "$impulse_out"
row "testbed, impulse elbow, FMU driving it:" 'driver + physics' "$impulse_fmu_out"
row "whole run loop (FMU, measurements, CSV):" 'run per step' "$run_out"
printf '%-44s %s\n' "MuJoCo, mj_step (C loop):" "$(grep '^mj_step (nstep' <<<"$mj_out" | sed 's/^[^:]*: *//')"
printf '%-44s %s\n' "MuJoCo, mj_step + Python control:" "$(grep '^mj_step + Python' <<<"$mj_out" | sed 's/^[^:]*: *//')"
