"""hydromuscle-sweep: design studies of the HydraulicMuscleBundle FMU (fmpy) and of the
hydromuscle rapier rig (`hydromuscle-testbed`) on Dask distributed.

A study file (TOML, :mod:`hydromuscle_sweep.study`) names the target, fixed start values,
the parameters and their design, the metrics and the stop time and step; every case is
checked against the archive's modelDescription and its initialisation before anything is
submitted. Cases run in batches on Dask workers (:mod:`hydromuscle_sweep.engine`), each
worker extracting the archive it was sent once and reusing one FMU instance; one row per
case goes to Parquet as batches finish (:mod:`hydromuscle_sweep.results`).
"""

__version__ = "0.1.0"
