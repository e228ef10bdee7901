"""Rerun recordings of the testbed's run folders.

`python -m hydromuscle_recording write RUN_DIR --out FILE.rrd` reads the run folder's
`frames.csv` and `timeseries.csv` (columns found by name), `summary.json` and the
scenario file, and the fibers' drawn shapes that `hydromuscle-testbed view` computes from
the frame log and writes to its standard input, and logs them on the simulation-time
timeline `sim_time`:

- `hydromuscle_arm_rig/...`: the rig of `urdf/arm.urdf` (the SDK's URDF loader), posed at
  every recorded frame by its two free joints (`elbow`: theta; `carriage`: q);
- `bundle/fiber[k]`: every fiber as a line strip along its drawn shape, coloured by its
  motor unit, pale while it is buckled (slack);
- `series/<FMU variable>`: the time series under the archives' variable names
  (`arm.angle`, `unit[k].pressure`, ...), each with its unit in its series name;
- `scenario`, `summary`: the scenario file and the run summary as text.
"""

PINNED_RERUN = "0.36.3"
