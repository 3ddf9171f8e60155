"""BioFishPilot.fmu: a Lua mission's guidance as its own FMU. It validates, its
inputs and outputs connect to BioFish.fmu by name, the pair reproduces
`biofish run` of the same mission, rollback is exact, libcosim steps it, and a
bad mission_script is refused with the file's name."""

import csv
import os
import pathlib
import shutil
import subprocess
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import ERROR, OK, ROOT, Log, fmu_file, raw

BIN = os.environ.get("BIOFISH_BIN", str(ROOT / "target" / "release" / "biofish"))
MISSION = "lua/missions/default.lua"
# lua/missions/default.lua: sample_time 0.5 s, dt 2.5 ms (the seed's, also
# BioFish.fmu's default), initial speed 1.14 m/s.
SAMPLE, DT, SPEED = 0.5, 0.0025, 1.14
# Through the first turn (at about 6.5 s the tail root goes to -60 degrees).
STOP = 12.0
INPUTS = ["x", "y", "theta", "u", "v", "omega", "speed", "tail_root_angle"]
SETPOINTS = [f"joint_angle[{i}]" for i in range(1, 7)]


def pilot_file() -> pathlib.Path:
    return fmu_file().parent / "BioFishPilot.fmu"


@pytest.fixture(scope="module")
def pilot_dir():
    path = pilot_file()
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with `cargo xtask fmu`")
    d = extract(str(path), unzipdir=tempfile.mkdtemp(prefix="biofish pilot "))
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def fish_dir(fmu_path):
    d = extract(fmu_path, unzipdir=tempfile.mkdtemp(prefix="biofish fish "))
    yield d
    shutil.rmtree(d, ignore_errors=True)


class Pair:
    """Slaves on extracted FMUs, freed at the end of a test."""

    def __init__(self):
        self.made = []

    def new(self, unzipdir, name):
        md = read_model_description(unzipdir)
        log = Log()
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate(callbacks=log.callbacks, loggingOn=True)
        s.log, s.vr = log, {v.name: v.valueReference for v in md.modelVariables}
        self.made.append(s)
        return s

    def close(self):
        for s in self.made:
            s.fmi2FreeInstance(s.component)
            s.freeLibrary()


@pytest.fixture
def pair():
    p = Pair()
    yield p
    p.close()


def start_pilot(pilot, script=MISSION):
    pilot.setupExperiment(startTime=0.0)
    pilot.setString([pilot.vr["mission_script"]], [script])
    pilot.enterInitializationMode()
    return raw(pilot, "fmi2ExitInitializationMode", pilot.component)


def test_the_pilot_fmu_validates_and_mirrors_biofish_fmu_names(fmu_path):
    assert validate_fmu(str(pilot_file())) == []
    pilot = read_model_description(str(pilot_file()))
    fish = read_model_description(fmu_path)
    assert pilot.guid != fish.guid
    assert pilot.coSimulation.modelIdentifier == "BioFishPilot"
    causality = {v.name: v.causality for v in fish.modelVariables}
    for v in pilot.modelVariables:
        if v.causality == "input":
            assert causality[v.name] == "output", v.name
        if v.name in SETPOINTS:
            assert v.causality == "output" and causality[v.name] == "input", v.name
    names = {v.name for v in pilot.modelVariables}
    assert set(INPUTS + SETPOINTS + ["cross_track_error", "waypoint_index", "mission_script"]) == names


def cosimulate(pair, fish_dir, pilot_dir, stop=STOP, h=SAMPLE):
    """Fish and pilot in a Jacobi loop at step h; (t, x, y) at the communication points."""
    fish, pilot = pair.new(fish_dir, "fish"), pair.new(pilot_dir, "pilot")
    fish.setupExperiment(startTime=0.0)
    fish.setReal([fish.vr["dt"], fish.vr["initial_speed"]], [DT, SPEED])
    fish.enterInitializationMode()
    fish.exitInitializationMode()
    fish_out = [fish.vr[n] for n in INPUTS]
    pilot_in = [pilot.vr[n] for n in INPUTS]
    pilot_out = [pilot.vr[n] for n in SETPOINTS]
    fish_in = [fish.vr[n] for n in SETPOINTS]
    pilot.setupExperiment(startTime=0.0)
    pilot.setString([pilot.vr["mission_script"]], [MISSION])
    pilot.enterInitializationMode()
    pilot.setReal(pilot_in, fish.getReal(fish_out))
    pilot.exitInitializationMode()
    rows = [(0.0, *fish.getReal([fish.vr["x"], fish.vr["y"]]))]
    n = round(stop / h)
    for k in range(n):
        t = k * h
        fish.setReal(fish_in, pilot.getReal(pilot_out))
        pilot.setReal(pilot_in, fish.getReal(fish_out))
        assert raw(fish, "fmi2DoStep", fish.component, t, h, 1) == OK
        assert raw(pilot, "fmi2DoStep", pilot.component, t, h, 1) == OK
        rows.append(((k + 1) * h, *fish.getReal([fish.vr["x"], fish.vr["y"]])))
    return np.array(rows), pilot


def reference_run(tmp_path):
    out = tmp_path / "run"
    subprocess.run([BIN, "run", str(ROOT / MISSION), "--duration", str(STOP), "--no-plots",
                    "--out", str(out)], check=True, capture_output=True)
    with open(out / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    return np.array([[float(r["t"]), float(r["x"]), float(r["y"])] for r in rows])


# Largest distance between the pair's and `biofish run`'s centre of mass at the
# communication points over STOP s, by communication step, at dt = 2.5 ms:
# measured 0.788 m at h = 0.5 s (the mission's sample time), 0.193 m at 0.1 s,
# 0.157 m at 0.05 s and 0.117 m at h = dt (at dt = 0.01 s they were 0.833,
# 0.180, 0.135 and 0.096 m). The bounds are twice the measured values. The gap is
# sample and hold: the pilot sees the vehicle only at communication points, so
# a command decided at t reaches the fish as the setpoint held over
# [t + h, t + 2h], a staircase of the exact ramp `biofish run` imposes; and
# the fish follows setpoints with its servo (servo_frequency) where `biofish
# run` prescribes the kinematics exactly; at h = dt the servo lag and a one-dt
# delay remain (not measured separately).
MEASURED = {0.5: 0.788, 0.1: 0.193}


@pytest.mark.parametrize("h", sorted(MEASURED, reverse=True))
def test_fish_and_pilot_reproduce_biofish_run(pair, fish_dir, pilot_dir, tmp_path, h):
    rows, pilot = cosimulate(pair, fish_dir, pilot_dir, h=h)
    ref = reference_run(tmp_path)
    at = [np.argmin(np.abs(ref[:, 0] - t)) for t in rows[:, 0]]
    assert np.allclose(ref[at, 0], rows[:, 0], atol=1e-9)
    gap = np.hypot(ref[at, 1] - rows[:, 1], ref[at, 2] - rows[:, 2])
    print(f"h = {h} s: largest position difference to biofish run over {STOP} s: {gap.max():.3e} m")
    # The vehicle turned onto the second leg (x = 8 m, heading +y), like biofish run.
    assert ref[-1, 2] > 4.0 and rows[-1, 2] > 4.0
    assert gap.max() < 2.0 * MEASURED[h], gap.max()
    # Before the first turn both go straight: the same run to round-off.
    straight = rows[:, 0] <= 6.0
    assert gap[straight].max() < 1e-9, gap[straight].max()
    assert pilot.getInteger([pilot.vr["waypoint_index"]])[0] >= 1


def test_rollback_gives_bit_identical_outputs(pair, pilot_dir):
    pilot = pair.new(pilot_dir, "pilot")
    assert start_pilot(pilot) == OK
    inputs = [pilot.vr[n] for n in INPUTS]
    outs = [pilot.vr[n] for n in SETPOINTS + ["cross_track_error"]]
    t = 0.0
    for k in range(4):
        pilot.setReal(inputs, [0.9 * t, 0.3 * t, 0.2, SPEED, 0.01, 0.05, SPEED, 0.1])
        pilot.doStep(currentCommunicationPoint=t, communicationStepSize=SAMPLE)
        t += SAMPLE
    state = pilot.getFMUstate()
    serialized = pilot.serializeFMUstate(state)

    def advance():
        values = []
        for k in range(3):
            tk = t + k * SAMPLE
            pilot.setReal(inputs, [0.9 * tk, 0.4 * tk, 0.3, SPEED, 0.02, 0.1, SPEED, 0.2])
            assert raw(pilot, "fmi2DoStep", pilot.component, tk, SAMPLE, 1) == OK
            values.append(pilot.getReal(outs) + pilot.getInteger([pilot.vr["waypoint_index"]]))
        return values

    first = advance()
    pilot.setFMUstate(state)
    again = advance()
    pilot.setFMUstate(pilot.deSerializeFMUstate(serialized))
    third = advance()
    pilot.freeFMUstate(state)
    assert first == again == third
    # The steps did something: the setpoints moved.
    assert len({tuple(v[:6]) for v in first}) > 1


def test_a_bad_mission_script_is_refused_naming_the_file(pair, pilot_dir):
    pilot = pair.new(pilot_dir, "pilot")
    assert start_pilot(pilot, "lua/missions/no_such_mission.lua") == ERROR
    assert "no_such_mission.lua" in pilot.log.text(), pilot.log.text()
    other = pair.new(pilot_dir, "pilot2")
    assert start_pilot(other, "") == ERROR
    assert "mission_script" in other.log.text()


def test_libcosim_loads_and_steps_the_pilot():
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    md = read_model_description(str(pilot_file()))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    execution = CosimExecution.from_step_size(step_size=int(SAMPLE * 1e9))
    slave = execution.add_local_slave(
        local_slave=CosimLocalSlave(fmu_path=str(pilot_file()), instance_name="pilot"))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    assert execution.string_initial_value(slave, vr["mission_script"], MISSION)
    # A vehicle 1 m left of the first leg, heading along it: guidance steers right.
    assert execution.real_initial_value(slave, vr["y"], 1.0)
    assert execution.real_initial_value(slave, vr["speed"], SPEED)
    assert execution.simulate_until(target_time=int(2.0 * 1e9))
    q = observer.last_real_values(slave, [vr[n] for n in SETPOINTS])
    xte = observer.last_real_values(slave, [vr["cross_track_error"]])[0]
    assert all(np.isfinite(q)) and any(abs(a) > 1e-3 for a in q), q
    assert xte == pytest.approx(1.0, abs=1e-9)
