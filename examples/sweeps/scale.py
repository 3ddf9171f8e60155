"""Throughput of biofish_sweep: a bare in-process fmpy loop against LocalClusters.

    RAYON_NUM_THREADS=1 python examples/sweeps/scale.py [--points 24] [--stop 1.0] [--repeats 3]
    RAYON_NUM_THREADS=1 perf stat -e instructions:u python examples/sweeps/scale.py --only inprocess|1|2

The same N points (the swim at 1 Hz, dt = 10 ms, `--stop` s each, K varied) run
(a) one after another in this process through `FmuRunner` (the fmpy calls of a
point and nothing else: no Dask, no FMU host, no Parquet), and (b) through
`run_sweep` on a LocalCluster of 1 and 2 workers into a fresh results folder.
For each, the minimum over the repeats of: the wall time of the whole call
(with the cluster's start and stop), and the steady throughput from the points'
completion times ((N − 1) / (last − first finish)). The overhead per point is
the 1-worker steady time per point minus the in-process time per point. Times
on a shared machine are noisy; `--only` runs one variant once so that `perf stat`
can count the instructions of all its processes (client, scheduler, workers,
FMU hosts), which the load does not change.
"""

from __future__ import annotations

import argparse
import pathlib
import tempfile
import time

import numpy as np
import pyarrow.parquet as pq

from biofish_sweep import parse, run_sweep
from biofish_sweep.fmu import FmuRunner
from biofish_sweep.runner import payload

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=24)
    ap.add_argument("--stop", type=float, default=1.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "BioFish.fmu"))
    ap.add_argument("--only", choices=["inprocess", "1", "2"],
                    help="run one variant once (for `perf stat -e instructions:u`, which counts every process)")
    args = ap.parse_args()
    sweep = parse({"grid": {"tail_stiffness": {"logspace": [20.0, 320.0, args.points]}},
                   "stop_time": args.stop, "parameters": {"dt": 0.01},
                   "maneuver": {"name": "swim"}, "metrics": {"v": {"kind": "speed_at", "t": args.stop}}})
    points = sweep.points()
    n = len(points)
    if args.only == "inprocess":
        runner = FmuRunner(args.fmu)
        for p in points:
            assert runner.run(payload(p))["status"] == "ok"
        runner.close()
        return
    if args.only is not None:
        with tempfile.TemporaryDirectory() as out:
            assert run_sweep(sweep, args.fmu, out, workers=int(args.only), progress=False).failed == 0
        return

    best_inproc = np.inf
    for _ in range(args.repeats):
        runner = FmuRunner(args.fmu)
        t0 = time.perf_counter()
        for p in points:
            assert runner.run(payload(p))["status"] == "ok"
        best_inproc = min(best_inproc, time.perf_counter() - t0)
        runner.close()
    print(f"in-process fmpy loop: {n} points in {best_inproc:.2f} s: {n / best_inproc:.2f} points/s, "
          f"{1e3 * best_inproc / n:.0f} ms/point")

    steady_1 = None
    for workers in (1, 2):
        best_wall, best_steady = np.inf, np.inf
        for _ in range(args.repeats):
            with tempfile.TemporaryDirectory() as out:
                t0 = time.perf_counter()
                report = run_sweep(sweep, args.fmu, out, workers=workers, progress=False)
                wall = time.perf_counter() - t0
                assert report.failed == 0
                done = np.sort(pq.read_table(pathlib.Path(out) / "results.parquet").column("finished_at").to_numpy())
                best_wall = min(best_wall, wall)
                best_steady = min(best_steady, (done[-1] - done[0]) / (n - 1))
        if workers == 1:
            steady_1 = best_steady
        print(f"LocalCluster, {workers} worker(s): whole run {best_wall:.2f} s ({n / best_wall:.2f} points/s); "
              f"steady {1 / best_steady:.2f} points/s ({1e3 * best_steady:.0f} ms/point)")
    assert steady_1 is not None
    print(f"overhead per point (1 worker, steady, against the in-process loop): "
          f"{1e3 * (steady_1 - best_inproc / n):.1f} ms")


if __name__ == "__main__":
    main()
