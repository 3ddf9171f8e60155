"""``python -m biofish_sweep run SWEEP.toml [--scheduler ADDRESS] [--out DIR] [--workers N]``."""

from __future__ import annotations

import argparse
import os
import pathlib
import sys

from .runner import run_sweep
from .spec import SpecError, load


def fmu_default() -> str:
    """$BIOFISH_FMU, else target/fmu/BioFish.fmu under the current folder."""
    return os.environ.get("BIOFISH_FMU", str(pathlib.Path("target") / "fmu" / "BioFish.fmu"))


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status (1 when a point failed, 2 on bad input)."""
    parser = argparse.ArgumentParser(prog="python -m biofish_sweep", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run (or resume) a sweep")
    run.add_argument("sweep", type=pathlib.Path, help="the sweep file (TOML)")
    run.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster here)")
    run.add_argument("--out", type=pathlib.Path, help="results folder (default: sweeps/NAME); a rerun resumes")
    run.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    run.add_argument("--fmu", default=None, help="BioFish.fmu (default: $BIOFISH_FMU or target/fmu/BioFish.fmu)")
    run.add_argument("--retry-failed", action="store_true", help="rerun points recorded with an error or a timeout")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        sweep = load(args.sweep)
    except SpecError as e:
        print(f"biofish_sweep: {e}", file=sys.stderr)
        return 2
    if args.workers < 1:
        print(f"biofish_sweep: --workers {args.workers} must be at least 1", file=sys.stderr)
        return 2
    fmu = args.fmu or fmu_default()
    if not pathlib.Path(fmu).is_file():
        print(f"biofish_sweep: the FMU {fmu} does not exist (build it with `cargo xtask fmu`, or pass --fmu)",
              file=sys.stderr)
        return 2
    out = args.out or pathlib.Path("sweeps") / sweep.name
    report = run_sweep(sweep, fmu, out, scheduler=args.scheduler, workers=args.workers,
                       retry_failed=args.retry_failed, progress=not args.no_progress)
    print(f"{report.total} points: {report.skipped} already done, {report.ran} run "
          f"({report.failed} failed) in {report.seconds:.1f} s; results in {out / 'results.parquet'}")
    return 1 if report.failed else 0


if __name__ == "__main__":
    sys.exit(main())
