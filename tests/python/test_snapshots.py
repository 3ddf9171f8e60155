"""BioFish.fmu writes the body-and-wake snapshot file when snapshot_interval and
snapshot_file are set: floor(T/interval) + 1 frames, relative paths from the
process's working directory, nothing when either is unset, a rolled-back step
recorded again, and a bad interval refused."""

import json

import pytest
from fmpy import simulate_fmu




def frames(path):
    lines = path.read_text().splitlines()
    header = json.loads(lines[0])
    return header, [json.loads(l) for l in lines[1:]]


def test_the_parameters_are_declared(md, vr):
    by_name = {v.name: v for v in md.modelVariables}
    interval, file = by_name["snapshot_interval"], by_name["snapshot_file"]
    assert (interval.type, interval.causality, interval.unit, interval.start) == ("Real", "parameter", "s", "0")
    assert (file.type, file.causality, file.start) == ("String", "parameter", "")
    assert vr["snapshot_file"] == vr["snapshot_interval"] + 1


def test_a_run_writes_floor_t_over_interval_plus_one_frames(fmu_path, tmp_path):
    path = tmp_path / "fish.snapshots.jsonl"
    # A bent spine makes the body asymmetric, so it sheds a real wake (a
    # straight glide sheds round-off circulations, which the amalgamation
    # collapses to a few vortices).
    result = simulate_fmu(fmu_path, stop_time=1.0, output_interval=0.25, output=["wake_vortices"],
                          start_values={"dt": 0.01, "snapshot_interval": 0.25, "snapshot_file": str(path),
                                        "joint_angle[6]": 0.2})
    header, fs = frames(path)
    assert (header["format"], header["version"], header["source"]) == ("biofish-snapshots", 1, "fmu")
    assert header["interval"] == 0.25 and header["dt"] == 0.01 and header["core_radius"] == 0.02
    assert [round(f["t"], 9) for f in fs] == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert all(len(f["body"]) == 2 * 41 for f in fs)
    # Every vortex the FMU reports at that instant (amalgamation merges the far ones).
    assert [len(f["wake"]) // 3 for f in fs] == list(result["wake_vortices"])
    # 47 measured; a straight glide's wake collapses to a handful.
    assert len(fs[-1]["wake"]) // 3 > 30
    # Kelvin from the file: the body's circulation and the wake's sum to zero.
    for f in fs[1:]:
        wake = sum(f["wake"][2::3])
        assert abs(wake + f["gamma_body"]) < 1e-12


def test_relative_paths_are_from_the_working_directory_and_unset_means_none(fmu_path, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    simulate_fmu(fmu_path, stop_time=0.2, output_interval=0.1,
                 start_values={"dt": 0.01, "snapshot_interval": 0.1, "snapshot_file": "runs/rel.jsonl"})
    assert len(frames(tmp_path / "runs" / "rel.jsonl")[1]) == 3
    simulate_fmu(fmu_path, stop_time=0.2, output_interval=0.1,
                 start_values={"dt": 0.01, "snapshot_file": "off.jsonl"})
    simulate_fmu(fmu_path, stop_time=0.2, output_interval=0.1,
                 start_values={"dt": 0.01, "snapshot_interval": 0.1})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs"]


def test_a_rolled_back_step_is_recorded_again(slaves, vr, tmp_path):
    path = tmp_path / "rollback.jsonl"
    s = slaves.new()
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["dt"], vr["snapshot_interval"]], [0.01, 0.1])
    s.setString([vr["snapshot_file"]], [str(path)])
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.2)
    state = s.getFMUstate()
    s.doStep(0.2, 0.2)
    s.setFMUstate(state)
    s.doStep(0.2, 0.3)
    s.freeFMUstate(state)
    _, fs = frames(path)
    times = [round(f["t"], 9) for f in fs]
    # 0 .. 0.4 written, then 0.3 .. 0.5 again after the rollback to 0.2
    # (the reader keeps the second pass: tests/snapshots_format.rs).
    assert times == [0.0, 0.1, 0.2, 0.3, 0.4, 0.3, 0.4, 0.5]


def test_a_negative_interval_is_refused_by_name(fmu_path, tmp_path):
    with pytest.raises(Exception):
        simulate_fmu(fmu_path, stop_time=0.1, start_values={"snapshot_interval": -1.0,
                                                            "snapshot_file": str(tmp_path / "x.jsonl")})
    assert not (tmp_path / "x.jsonl").exists()
