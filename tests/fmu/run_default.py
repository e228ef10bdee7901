"""Runs the default experiment of a HydraulicMuscleBundle archive with fmpy and writes
the results as CSV (used by scripts/run.sh): python run_default.py FMU OUT.csv"""
import sys

from fmpy import read_model_description, simulate_fmu
from fmpy.util import write_csv


def main(fmu, out):
    md = read_model_description(fmu)
    exp = md.defaultExperiment
    result = simulate_fmu(fmu, step_size=exp.stepSize, output_interval=0.01)
    write_csv(out, result)
    names = result.dtype.names
    print(f"{fmu}: {len(result)} samples, t = {result['time'][0]} .. {result['time'][-1]} s -> {out}")
    for key in ("arm.angle", "reference.angle", "recruitment.level", "bundle.tension", "supply.flow"):
        if key in names:
            col = result[key]
            print(f"  {key}: start {col[0]:.6g}, end {col[-1]:.6g}, min {col.min():.6g}, max {col.max():.6g}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
