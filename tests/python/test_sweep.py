"""biofish_sweep on dask.distributed: a 2-worker LocalCluster sweep of short points,
resume after the run is killed mid-way, failing points recorded with their errors,
a hung FMU host killed and replaced, and a point on the cluster bit-identical to
the same point run alone in this process."""

import json
import os
import pathlib
import signal
import struct
import subprocess
import sys
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

from conftest import ROOT

from biofish_sweep import load, parse, run_in_process, run_sweep
from biofish_sweep.runner import payload
from biofish_sweep.server import Host

SHORT = ROOT / "tests" / "python" / "sweeps" / "short.toml"


def rows(out):
    return {r["key"]: r for r in pq.read_table(out / "results.parquet").to_pylist()}


def bits(values):
    return [struct.pack("<d", v) for v in values]


@pytest.fixture(scope="module")
def short_run(fmu_path, tmp_path_factory):
    """The short sweep (6 points of 0.3 s) on a 2-worker LocalCluster."""
    out = tmp_path_factory.mktemp("short")
    sweep = load(SHORT)
    report = run_sweep(sweep, fmu_path, out, workers=2, progress=False)
    return sweep, out, report


def test_a_two_worker_local_cluster_runs_every_point(short_run):
    sweep, out, report = short_run
    assert (report.total, report.skipped, report.ran, report.failed) == (6, 0, 6, 0)
    assert report.dashboard.startswith("http://")
    got = rows(out)
    assert sorted(got) == sorted(p.key for p in sweep.points())
    for r in got.values():
        assert r["status"] == "ok", r["error"]
        # A 2 Hz, 30 deg swim from 0.11 m/s for 0.3 s accelerates the vehicle and
        # costs energy; a tail joint torque of 100 N.m would be absurd.
        assert 0.11 < r["metric.speed"] < 1.0, r
        assert 0.0 < r["metric.energy"] < 50.0, r
        assert 0.0 < r["metric.peak_torque"] < 100.0, r
    # At most two worker processes served the points (one FMU host each).
    assert 1 <= len({r["worker_pid"] for r in got.values()}) <= 2
    manifest = json.loads((out / "manifest.json").read_text())
    assert [p["key"] for p in manifest["points"]] == [p.key for p in sweep.points()]


def test_a_point_on_the_cluster_is_bit_identical_to_the_point_alone(short_run, fmu_path):
    sweep, out, _ = short_run
    point = sweep.points()[4]
    alone = run_in_process(point, fmu_path)
    clustered = pq.read_table(out / "points" / f"{point.key}.parquet").to_pylist()[0]
    series = [k for k in alone if k.startswith("series.")]
    assert set(series) == {"series.t", "series.speed", "series.tail_root_angle"}
    for k in series + [k for k in alone if k.startswith("metric.")]:
        a = alone[k] if isinstance(alone[k], list) else [alone[k]]
        b = clustered[k] if isinstance(clustered[k], list) else [clustered[k]]
        assert bits(a) == bits(b), k


def test_a_rerun_skips_every_finished_point(short_run, fmu_path):
    sweep, out, _ = short_run
    before = {p.name: p.read_bytes() for p in (out / "points").glob("*.parquet")}
    report = run_sweep(sweep, fmu_path, out, workers=1, progress=False)
    assert (report.skipped, report.ran) == (6, 0)
    assert {p.name: p.read_bytes() for p in (out / "points").glob("*.parquet")} == before


def test_a_killed_run_resumes_without_recomputing_or_losing_a_point(fmu_path, tmp_path):
    spec = tmp_path / "resume.toml"
    spec.write_text(SHORT.read_text().replace('name = "short"', 'name = "resume"')
                    .replace("stop_time = 0.3", "stop_time = 0.6")
                    .replace("tail_damping = [1.0, 4.0]", "tail_damping = [1.0, 2.0, 4.0]")
                    .replace("t = 0.3", "t = 0.6"))
    out = tmp_path / "out"
    env = dict(os.environ, BIOFISH_FMU=fmu_path)
    proc = subprocess.Popen([sys.executable, "-m", "biofish_sweep", "run", str(spec), "--out", str(out),
                             "--workers", "2", "--no-progress"], env=env, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 90
    try:
        while len(list((out / "points").glob("*.parquet"))) < 3:
            assert proc.poll() is None, "the sweep ended before it could be interrupted"
            assert time.monotonic() < deadline, "no point finished in 90 s"
            time.sleep(0.02)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    done = {p.name: p.read_bytes() for p in (out / "points").glob("*.parquet")}
    assert 3 <= len(done) < 9, "the run was not interrupted mid-way"
    report = run_sweep(load(spec), fmu_path, out, workers=2, progress=False)
    assert report.skipped == len(done) and report.ran == 9 - len(done) and report.failed == 0
    after = {p.name: p.read_bytes() for p in (out / "points").glob("*.parquet")}
    assert len(after) == 9
    for name, data in done.items():
        assert after[name] == data, f"{name} was recomputed"
    assert len(rows(out)) == 9


FAILING = """
stop_time = 1.5
timeout = 60.0
[grid]
tail_stiffness = [-1.0, 0.01]
[parameters]
dt = 0.005
tail_damping = 0.0
initial_speed = 0.0
[maneuver]
name = "turn"
angle_deg = 60.0
ramp_time = 0.1
[metrics]
energy = { kind = "energy" }
"""


def test_failing_points_are_recorded_with_their_errors(fmu_path, tmp_path):
    import tomllib

    # A rejected parameter (fmi2Error) and a diverging point (fmi2Discard: a tail
    # with almost no stiffness and no damping, bent 60° from rest, whips within
    # 0.05 s: the implicit midpoint folds the skin onto itself at 0.035 s, the
    # extrapolated midpoint, the default, loses the stage's positive-definite
    # mass matrix at 0.0425 s), then a point whose time limit runs out.
    sweep = parse(tomllib.loads(FAILING))
    slow = parse(tomllib.loads(SHORT.read_text().replace("stop_time = 0.3", "stop_time = 5.0")
                               .replace("timeout = 60.0", "timeout = 0.2").replace("t = 0.3", "t = 5.0")))
    for s in (sweep, slow):
        report = run_sweep(s, fmu_path, tmp_path / s.name, workers=2, progress=False)
        assert report.failed == report.total
    got = list(rows(tmp_path / sweep.name).values())
    by_k = {r["param.tail_stiffness"]: r for r in got}
    bad = by_k[-1.0]
    assert bad["status"] == "error"
    assert "tail_stiffness" in bad["error"] and "fmi2SetReal" in bad["error"], bad["error"]
    diverged = by_k[0.01]
    assert diverged["status"] == "error"
    cause = ("intersects itself", "mass matrix is not positive definite")
    assert "status 2 (discard)" in diverged["error"] and any(c in diverged["error"] for c in cause), diverged["error"]
    for r in rows(tmp_path / slow.name).values():
        assert r["status"] == "timeout" and "time limit" in r["error"], r
        assert r["seconds"] < 30.0


def test_a_host_that_does_not_answer_is_killed_and_replaced(fmu_path):
    point = load(SHORT).points()[0]
    host = Host(fmu_path, grace=0.0)
    try:
        hung = dict(payload(point), timeout=0.0)  # no time at all: the host cannot answer
        r = host.run(hung)
        assert r["status"] == "timeout" and "was killed" in r["error"], r
        r = host.run(payload(point))
        assert r["status"] == "ok" and host.restarts == 1, r
        alone = run_in_process(point, fmu_path)
        assert bits(r["series.speed"]) == bits(alone["series.speed"])
    finally:
        host.close()


def test_a_mission_point_flies_and_a_disabled_script_is_a_warning(fmu_path, tmp_path):
    # The shipped square mission steers the vehicle (inputs ignored); a hostile
    # script in an endless, memory-copying loop is stopped by the FMU's sandbox and
    # disabled (fmi2Warning): the point finishes, the warning is in the row.
    hostile = ROOT / "tests" / "hostile" / "big_copies_loop.lua"
    doc = {"grid": {"tail_damping": [2.6]}, "stop_time": 0.5, "timeout": 60.0,
           "outputs": ["x", "waypoint_index"],
           "metrics": {"x": {"kind": "final", "output": "x"}},
           "case": [{"name": "square", "mission": {"script": "lua/missions/square_los.lua"}},
                    {"name": "hostile", "mission": {"script": str(hostile)}}]}
    report = run_sweep(parse(doc), fmu_path, tmp_path, workers=1, progress=False)
    assert report.failed == 0
    got = {r["case"]: pq.read_table(tmp_path / "points" / f"{k}.parquet").to_pylist()[0]
           for k, r in rows(tmp_path).items()}
    # 0.5 s from 1.14 m/s (inviscid, the spine nearly straight): 0.5-0.6 m travelled.
    x = got["square"]["series.x"]
    assert 0.5 < x[-1] - x[0] < 0.6, x
    assert got["square"]["warnings"] == ""
    assert "mission script disabled" in got["hostile"]["warnings"], got["hostile"]
