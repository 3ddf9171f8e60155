"""Running a sweep on dask.distributed, streaming the results to Parquet.

- **Cluster**: without a scheduler address a `LocalCluster` of `workers` processes
  with one thread each; with an address that cluster, as it is.
- **The FMU reaches the workers as bytes**: the client reads BioFish.fmu once and
  scatters it to every worker (`Client.scatter(..., broadcast=True)`); a worker
  writes it to a per-worker temporary folder, named by its sha256, and starts its
  FMU host (`server.Host`) on it. Nothing needs a shared file system or the
  package's files beyond an installed `biofish_sweep` on the workers.
- **One task per point**: the host is created once per worker process and reset
  between points. Tasks finish in any order; each finished point is written at
  once to ``OUT/points/KEY.parquet`` (written to a temporary name, then renamed,
  so a file is complete or absent), and ``OUT/manifest.json`` is rewritten the
  same way. ``OUT/results.parquet`` (all points, without the series) is written
  at the end.
- **Resume**: a point whose file exists is not run again. Its key hashes the
  case (spine input, stop time, fixed parameters, outputs, metrics) and the swept
  values, so editing any of these makes new points rather than reusing stale ones.
  ``retry_failed`` reruns points recorded with an error or a timeout.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import sys
import tempfile
import time
from dataclasses import dataclass
from typing import Any, Iterable, Mapping

import pyarrow as pa
import pyarrow.parquet as pq

from .spec import Point, Sweep

_HOSTS: dict[str, Any] = {}  # per worker process: FMU sha256 -> server.Host


def payload(point: Point) -> dict[str, Any]:
    """What a worker needs to run `point` (plain data, picklable)."""
    case = point.case.as_dict()
    return {
        "key": point.key,
        "index": point.index,
        "case": case,
        "values": dict(point.values),
        "parameters": point.parameters(),
        "timeout": point.case.timeout,
    }


def _host(fmu: bytes, sha: str) -> Any:
    """This worker process's FMU host for the FMU `fmu` (sha256 `sha`)."""
    from .server import Host

    host = _HOSTS.get(sha)
    if host is None:
        folder = pathlib.Path(tempfile.gettempdir()) / f"biofish-sweep-{os.getpid()}"
        folder.mkdir(exist_ok=True)
        path = folder / f"{sha[:16]}.fmu"
        if not path.exists():
            tmp = path.with_suffix(".tmp")
            tmp.write_bytes(fmu)
            os.replace(tmp, path)
        host = Host(str(path))
        _HOSTS[sha] = host
    return host


def run_task(p: Mapping[str, Any], fmu: bytes, sha: str) -> dict[str, Any]:
    """The Dask task: runs one point on this worker's FMU host."""
    row: dict[str, Any] = _host(fmu, sha).run(p)
    row["worker_pid"] = os.getpid()
    return row


def run_in_process(point: Point, fmu_path: str) -> dict[str, Any]:
    """Runs `point` alone in this process, with no Dask and no host (the reference
    a cluster run must equal bit for bit)."""
    from .fmu import FmuRunner

    runner = FmuRunner(fmu_path)
    try:
        return runner.run(payload(point))
    finally:
        runner.close()


def _atomic_write(path: pathlib.Path, write: Any) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    write(tmp)
    os.replace(tmp, path)


class Store:
    """The results folder: one Parquet file per finished point and a manifest."""

    def __init__(self, out: pathlib.Path, sweep: Sweep, fmu_sha: str) -> None:
        self.out = out
        self.points_dir = out / "points"
        self.points_dir.mkdir(parents=True, exist_ok=True)
        self.sweep = sweep
        self.fmu_sha = fmu_sha

    def path(self, key: str) -> pathlib.Path:
        """Where the point `key` is stored."""
        return self.points_dir / f"{key}.parquet"

    def status(self, key: str) -> str | None:
        """The recorded status of a point, or None when it has not finished."""
        p = self.path(key)
        if not p.exists():
            return None
        return str(pq.read_table(p, columns=["status"]).column("status")[0].as_py())

    def write(self, point: Point, row: Mapping[str, Any]) -> None:
        """Stores a finished point (atomically)."""
        full = {
            "key": point.key,
            "index": point.index,
            "case": point.case.name,
            **{f"param.{k}": v for k, v in point.values.items()},
            **row,
            "fmu_sha256": self.fmu_sha,
            "finished_at": time.time(),
        }
        table = pa.Table.from_pylist([full])
        _atomic_write(self.path(point.key), lambda tmp: pq.write_table(table, tmp))

    def write_manifest(self, points: Iterable[Point]) -> None:
        """The sweep's definition and its points' keys (atomically)."""
        manifest = {
            "sweep": self.sweep.name,
            "source": str(self.sweep.source) if self.sweep.source else None,
            "fmu_sha256": self.fmu_sha,
            "cases": [c.as_dict() for c in self.sweep.cases],
            "points": [{"key": p.key, "case": p.case.name, "values": dict(p.values)} for p in points],
        }
        text = json.dumps(manifest, indent=1)
        _atomic_write(self.out / "manifest.json", lambda tmp: tmp.write_text(text))

    def collect(self, points: Iterable[Point]) -> pa.Table:
        """All stored points of the sweep, without the series columns."""
        tables = []
        for p in points:
            if self.path(p.key).exists():
                t = pq.read_table(self.path(p.key))
                tables.append(t.select([c for c in t.column_names if not c.startswith("series.")]))
        return pa.concat_tables(tables, promote_options="default") if tables else pa.table({})


@dataclass
class Report:
    """What a run did."""

    total: int
    skipped: int
    ran: int
    failed: int
    seconds: float
    dashboard: str


def run_sweep(
    sweep: Sweep,
    fmu_path: str | pathlib.Path,
    out: str | pathlib.Path,
    scheduler: str | None = None,
    workers: int = 2,
    retry_failed: bool = False,
    progress: bool = True,
) -> Report:
    """Runs every point of `sweep` not yet stored in `out` on a Dask cluster."""
    from dask.distributed import Client, LocalCluster, as_completed

    fmu = pathlib.Path(fmu_path).read_bytes()
    sha = hashlib.sha256(fmu).hexdigest()
    store = Store(pathlib.Path(out), sweep, sha)
    points = sweep.points()
    store.write_manifest(points)
    todo = []
    for p in points:
        s = store.status(p.key)
        if s is None or (retry_failed and s != "ok"):
            todo.append(p)
    started = time.perf_counter()
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0")
        client = Client(cluster)
    else:
        client = Client(scheduler)
    dashboard = str(client.dashboard_link)
    print(f"biofish_sweep: {sweep.name}: {len(points)} points, {len(points) - len(todo)} already done, "
          f"{len(todo)} to run; dashboard {dashboard}", file=sys.stderr, flush=True)
    failed = 0
    try:
        if todo:
            fmu_future = client.scatter(fmu, broadcast=True)
            by_key = {p.key: p for p in todo}
            futures = [client.submit(run_task, payload(p), fmu_future, sha, key=f"point-{p.key}", pure=False) for p in todo]
            bar = None
            if progress:
                from tqdm import tqdm

                bar = tqdm(total=len(futures), unit="point", file=sys.stderr)
            for fut in as_completed(futures):
                key = str(fut.key).removeprefix("point-")
                try:
                    row = fut.result()
                except Exception as e:  # the task itself failed (e.g. its worker died)
                    row = {"key": key, "status": "error", "error": f"task failed: {type(e).__name__}: {e}", "seconds": float("nan")}
                failed += row["status"] != "ok"
                store.write(by_key[key], row)
                if bar is not None:
                    bar.update(1)
            if bar is not None:
                bar.close()
        table = store.collect(points)
        _atomic_write(store.out / "results.parquet", lambda tmp: pq.write_table(table, tmp))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return Report(total=len(points), skipped=len(points) - len(todo), ran=len(todo), failed=failed,
                  seconds=time.perf_counter() - started, dashboard=dashboard)
