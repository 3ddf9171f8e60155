"""BioFish.fmu with `mission_script` set: a shipped Lua mission drives the spine
under fmpy; a script that fails is disabled with file:line, the step returns
fmi2Warning and the vehicle keeps going."""

import math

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


def test_fmu_states_are_refused_while_a_script_drives(slaves, vr):
    s = slaves.new(logging_on=True)
    assert start_with_script(s, vr, "lua/missions/square_los.lua") == OK
    import ctypes
    state = ctypes.c_void_p()
    assert raw(s, "fmi2GetFMUstate", s.component, ctypes.byref(state)) == ERROR
    assert "mission_script" in s.log.text()
