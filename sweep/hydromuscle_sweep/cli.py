"""``hydromuscle-sweep``: run a study, plot a study folder.

    hydromuscle-sweep run STUDY.toml --out DIR [--scheduler tcp://HOST:8786] [--workers N] [--resume]
    hydromuscle-sweep plot DIR
    hydromuscle-sweep check STUDY.toml
"""

import argparse
import os
import sys

from .errors import SweepError


def _parser():
    p = argparse.ArgumentParser(prog="hydromuscle-sweep", description="Design studies of the HydraulicMuscleBundle FMU and the hydromuscle rig on Dask")
    from . import __version__

    p.add_argument("--version", action="version", version=f"hydromuscle-sweep {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a study file's cases (those not yet in DIR with --resume)")
    r.add_argument("study", help="study file (TOML)")
    r.add_argument("--out", required=True, help="study folder: results.parquet, study.json, figures")
    r.add_argument("--scheduler", help="address of a running Dask scheduler (default: $DASK_SCHEDULER_ADDRESS, else a LocalCluster)")
    r.add_argument("--workers", type=int, help="LocalCluster worker processes, one thread each (default: the core count; 0: serially in this process)")
    r.add_argument("--resume", action="store_true", help="complete DIR's table: skip the cases already in it")
    r.add_argument("--retry-failed", action="store_true", help="with --resume: rerun the cases whose row is 'failed'")
    r.add_argument("--plot", action="store_true", help="write the figures and report fragment afterwards (hydromuscle-sweep plot)")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress display")
    pl = sub.add_parser("plot", help="figures and the report fragment of a finished or partial study")
    pl.add_argument("dir", help="study folder")
    c = sub.add_parser("check", help="read and check a study file (and initialise every case) without running it")
    c.add_argument("study")
    return p


def main(argv=None):
    """Entry point; returns the exit status (1 for a study that cannot run, 2 when some
    cases failed)."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "run":
            from . import engine
            from .study import Study

            if args.workers is not None and args.workers < 0:
                raise SweepError(f"--workers {args.workers}: must be 0 (serial) or more")
            if args.retry_failed and not args.resume:
                raise SweepError("--retry-failed needs --resume")
            study = Study(args.study)
            s = engine.run(study, args.out, scheduler=args.scheduler, workers=args.workers, resume=args.resume, retry_failed=args.retry_failed, quiet=args.quiet)
            if args.plot:
                from . import plot

                for f in plot.plot(args.out):
                    print(f"sweep: wrote {f}")
            return 2 if s["failed"] else 0
        if args.command == "plot":
            from . import plot

            for f in plot.plot(args.dir):
                print(f"sweep: wrote {f}")
            return 0
        if args.command == "check":
            from . import precheck
            from .study import Study

            study = Study(args.study)
            secs = precheck.check(study)
            print(f"{args.study}: {len(study.cases)} cases in {len(study.groups)} groups, all initialise ({secs:.1f} s); parameters: {', '.join(study.parameter_columns())}")
            return 0
    except SweepError as e:
        print(f"hydromuscle-sweep: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("hydromuscle-sweep: interrupted; the finished cases are in the table (--resume goes on)", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
