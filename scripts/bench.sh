#!/usr/bin/env bash
# The testbed's speed beside MuJoCo's for a comparable arm (issue 4), on this machine:
#  - `hydromuscle-testbed bench`: the rapier rig, six fibers, buckled shapes, one core;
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
cargo build --release -q -p hydromuscle-testbed --bin hydromuscle-testbed
target="${CARGO_TARGET_DIR:-target}"
echo "== rapier testbed (hydromuscle-testbed bench --steps $steps)"
rust_out="$("$target/release/hydromuscle-testbed" bench --steps "$steps")"
echo "$rust_out"
echo
echo "== MuJoCo (bench/mujoco_arm.py --steps $steps)"
mj_out="$(.venv/bin/python bench/mujoco_arm.py --steps "$steps")"
echo "$mj_out"
echo
echo "== side by side (us per 1 ms step, one core)"
printf '%-44s %s\n' "testbed, driver + physics:" "$(grep '^driver + physics' <<<"$rust_out" | sed 's/^[^:]*: *//')"
printf '%-44s %s\n' "testbed, + shapes per 30 fps frame:" "$(grep '^+ shapes per 30 fps' <<<"$rust_out" | sed 's/^[^:]*: *//')"
printf '%-44s %s\n' "testbed, + shapes every step:" "$(grep '^+ shapes every step' <<<"$rust_out" | sed 's/^[^:]*: *//')"
printf '%-44s %s\n' "MuJoCo, mj_step (C loop):" "$(grep '^mj_step (nstep' <<<"$mj_out" | sed 's/^[^:]*: *//')"
printf '%-44s %s\n' "MuJoCo, mj_step + Python control:" "$(grep '^mj_step + Python' <<<"$mj_out" | sed 's/^[^:]*: *//')"
