"""BioFish.fmu with `mission_script` set: a shipped Lua mission drives the spine
under fmpy; a script that fails is disabled with file:line, the step returns
fmi2Warning and the vehicle keeps going."""

import ctypes
import math
import struct

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ERROR, OK, WARNING, raw

DT = 0.01
OUTPUTS = ["x", "y", "theta", "speed", "tail_root_angle", "cross_track_error", "waypoint_index"]


def test_a_shipped_mission_drives_the_vehicle_under_fmpy(fmu_path):
    r = simulate_fmu(fmu_path, stop_time=6.0, output_interval=0.05, output=OUTPUTS,
                     start_values={"dt": DT, "mission_script": "lua/missions/square_los.lua"})
    for name in OUTPUTS:
        assert np.all(np.isfinite(r[name])), name
    # Guidance steers: the tail root moves and the cross-track error is reported.
    assert np.ptp(r["tail_root_angle"]) > 0.05
    assert np.max(np.abs(r["cross_track_error"])) > 0.0
    assert r["waypoint_index"][-1] >= 1
    # The joint_angle inputs (all zero here) are ignored: without the script the
    # spine stays straight.
    plain = simulate_fmu(fmu_path, stop_time=1.0, output_interval=0.05, output=OUTPUTS,
                         start_values={"dt": DT})
    assert np.ptp(plain["tail_root_angle"]) == 0.0


def start_with_script(slave, vr, script):
    slave.setupExperiment(startTime=0.0)
    slave.setReal([vr["dt"]], [DT])
    slave.setString([vr["mission_script"]], [script])
    slave.enterInitializationMode()
    return raw(slave, "fmi2ExitInitializationMode", slave.component)


FAILING = """
local Guidance = {}
Guidance.__index = Guidance
function Guidance:update(state)
  if state.t >= 0.5 then
    error("guidance lost its way")
  end
  return { tail_root = 0.3 }
end
return {
  duration = 10.0,
  sample_time = 0.1,
  waypoints = { { 0, 0 }, { 10, 0 } },
  guidance = setmetatable({}, Guidance),
}
"""


def test_a_failing_script_is_disabled_and_the_vehicle_keeps_stepping(slaves, vr, tmp_path):
    path = tmp_path / "failing.lua"
    path.write_text(FAILING)
    s = slaves.new(logging_on=True)
    assert start_with_script(s, vr, str(path)) == OK
    statuses = []
    t = 0.0
    for _ in range(20):
        statuses.append(raw(s, "fmi2DoStep", s.component, t, 0.1, 1))
        t += 0.1
    assert WARNING in statuses, statuses
    first = statuses.index(WARNING)
    assert all(st == OK for st in statuses[:first]) and all(st == OK for st in statuses[first + 1:])
    text = s.log.text()
    assert "mission script disabled" in text
    assert "failing.lua:6:" in text and "guidance lost its way" in text, text
    # The fallback is the straight command: the tail root returns towards zero.
    root = s.getReal([vr["tail_root_angle"]])[0]
    assert abs(root) < 0.05, root
    assert math.isfinite(s.getReal([vr["x"]])[0])


def test_a_syntax_error_fails_initialization_with_file_and_line(slaves, vr, tmp_path):
    path = tmp_path / "broken.lua"
    path.write_text("return {\n  duration = 1.0,\n  waypoints = { {0, 0}, {1, 0} \n")
    s = slaves.new(logging_on=True)
    assert start_with_script(s, vr, str(path)) == ERROR
    assert "broken.lua:" in s.log.text(), s.log.text()


def mission_outputs(slave, vr):
    """The mission and vehicle outputs, reals as bit patterns."""
    reals = ["x", "y", "theta", "speed", "tail_root_angle", "cross_track_error", "along_track_distance"]
    reals = [n for n in reals if n in vr]
    return (tuple(struct.pack("<d", v) for v in slave.getReal([vr[n] for n in reals]))
            + tuple(slave.getInteger([vr["waypoint_index"]])))


def fly(slave, vr, t0, t1, h=0.1):
    """Steps from t0 to t1; returns the statuses and the outputs after each step."""
    record, statuses = [], []
    for k in range(round((t1 - t0) / h)):
        statuses.append(raw(slave, "fmi2DoStep", slave.component, t0 + k * h, h, 1))
        record.append(mission_outputs(slave, vr))
    return statuses, record


def test_a_mission_rolls_back_bit_identically(slaves, vr):
    s = slaves.new(logging_on=True)
    assert start_with_script(s, vr, "lua/missions/square_los.lua") == OK
    fly(s, vr, 0.0, 1.0)
    state = s.getFMUstate()
    _, first = fly(s, vr, 1.0, 3.0)
    assert len(set(r[4] for r in first)) > 1, "guidance should move the tail root"
    s.setFMUstate(state)
    _, again = fly(s, vr, 1.0, 3.0)
    assert again == first
    # Updating the state in place, then rolling back to it.
    assert raw(s, "fmi2GetFMUstate", s.component, ctypes.byref(state)) == OK
    _, tail = fly(s, vr, 3.0, 3.5)
    s.setFMUstate(state)
    assert fly(s, vr, 3.0, 3.5)[1] == tail
    s.freeFMUstate(state)


def test_a_serialized_mission_continues_in_a_fresh_instance(slaves, vr):
    s = slaves.new("original")
    assert start_with_script(s, vr, "lua/missions/square_los.lua") == OK
    fly(s, vr, 0.0, 1.5)
    state = s.getFMUstate()
    data = s.serializeFMUstate(state)
    s.freeFMUstate(state)
    _, expected = fly(s, vr, 1.5, 3.0)
    fresh = slaves.new("fresh")
    restored = fresh.deSerializeFMUstate(data)
    fresh.setFMUstate(restored)
    fresh.freeFMUstate(restored)
    assert fly(fresh, vr, 1.5, 3.0)[1] == expected


def test_rolling_back_over_a_script_fault_replays_it(slaves, vr, tmp_path):
    path = tmp_path / "failing.lua"
    path.write_text(FAILING)
    s = slaves.new(logging_on=True)
    assert start_with_script(s, vr, str(path)) == OK
    fly(s, vr, 0.0, 0.3)
    before = s.getFMUstate()
    statuses, first = fly(s, vr, 0.3, 1.0)
    assert statuses.count(WARNING) == 1
    after = s.getFMUstate()
    _, later = fly(s, vr, 1.0, 1.5)
    # Back to before the fault: it happens again, at the same step.
    s.setFMUstate(before)
    assert fly(s, vr, 0.3, 1.0) == (statuses, first)
    # Back to after the fault: the script stays disabled, no new warning.
    s.setFMUstate(after)
    statuses, again = fly(s, vr, 1.0, 1.5)
    assert WARNING not in statuses and again == later
    s.freeFMUstate(before)
    s.freeFMUstate(after)
