"""Misuse of the FMI API returns the proper status with a log message, the process stays
alive, and a rejected input loses nothing: the instance steps on with its previous input."""

import ctypes
import math
import pathlib
import struct

import pytest
from fmpy.fmi2 import fmi2CoSimulation, fmi2ModelExchange

from conftest import DISCARD, ERROR, OK, WARNING, Log, raw, start

LAST_SUCCESSFUL_TIME, TERMINATED = 2, 3


def vrs(*refs):
    return (ctypes.c_uint * len(refs))(*refs)


def reals(*values):
    return (ctypes.c_double * len(values))(*values)


def instantiate_raw(slave, log, guid=None, resources=None, fmu_type=fmi2CoSimulation, logging_on=0):
    """fmi2Instantiate with the given arguments; returns the component (or None)."""
    guid = slave.guid if guid is None else guid
    if resources is None:
        resources = pathlib.Path(slave.unzipDirectory, "resources").as_uri()
    return slave._functions["fmi2Instantiate"](
        b"fish", fmu_type, guid.encode(), resources.encode() if resources != "" else None,
        ctypes.byref(log.callbacks), 0, logging_on)


def test_do_step_before_initialization_is_an_illegal_call(slaves, vr):
    s = slaves.new()
    assert raw(s, "fmi2DoStep", s.component, 0.0, 0.05, 1) == ERROR
    assert "Illegal call sequence" in s.log.text()
    assert raw(s, "fmi2GetReal", s.component, vrs(vr["x"]), 1, reals(0.0)) == ERROR
    # The instance is still usable in the right order.
    start(s, vr)
    s.doStep(0.0, 0.05)
    s.log.clear()
    assert raw(s, "fmi2ExitInitializationMode", s.component) == ERROR
    assert "Illegal call sequence" in s.log.text()
    assert raw(s, "fmi2CancelStep", s.component) == ERROR


@pytest.mark.parametrize("h", [0.0, -0.05, math.nan, math.inf])
def test_non_positive_or_non_finite_step_size_is_an_error(slaves, vr, h):
    s = slaves.new()
    start(s, vr)
    assert raw(s, "fmi2DoStep", s.component, 0.0, h, 1) == ERROR
    assert "communicationStepSize" in s.log.text()
    s.doStep(0.0, 0.05)
    assert s.getRealStatus(LAST_SUCCESSFUL_TIME) == 0.05


@pytest.mark.parametrize("h", [1e300, 1.0e6])
def test_a_step_of_more_internal_steps_than_a_call_may_take_is_refused_at_once(slaves, vr, h):
    # 1e6 s at dt = 0.01 s is 1e8 internal steps: refused, not run for days.
    s = slaves.new()
    start(s, vr, {"dt": 0.01})
    assert raw(s, "fmi2DoStep", s.component, 0.0, h, 1) == ERROR
    assert "split it into shorter communication steps" in s.log.text()
    s.doStep(0.0, 0.05)  # the instance is unchanged and still steps
    assert s.getRealStatus(LAST_SUCCESSFUL_TIME) == 0.05


def test_step_beyond_stop_time_is_an_error(slaves, vr):
    s = slaves.new()
    s.setupExperiment(startTime=0.0, stopTime=0.1)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.1)
    assert raw(s, "fmi2DoStep", s.component, 0.1, 0.05, 1) == ERROR
    assert "stopTime" in s.log.text()


def test_wrong_communication_point_is_an_error(slaves, vr):
    s = slaves.new()
    start(s, vr)
    assert raw(s, "fmi2DoStep", s.component, 1.0, 0.05, 1) == ERROR
    assert "currentCommunicationPoint" in s.log.text()


def outputs(s, md):
    refs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    return [struct.pack("<d", x) for x in s.getReal(refs)]


@pytest.mark.parametrize("bad", [math.nan, math.inf, 2.0, -1.1])
def test_rejected_input_keeps_the_previous_one(slaves, md, vr, bad):
    j1, j2 = vr["joint_angle[1]"], vr["joint_angle[2]"]
    ref, s = slaves.new("reference"), slaves.new("misused")
    for x in (ref, s):
        start(x, vr, {"dt": 0.01})
        x.setReal([j1, j2], [0.3, -0.2])
        x.doStep(0.0, 0.1)
    assert raw(s, "fmi2SetReal", s.component, vrs(j1), 1, reals(bad)) == ERROR
    assert "joint_angle[1]" in s.log.text() and "kept" in s.log.text()
    # A call setting several values applies all or none.
    assert raw(s, "fmi2SetReal", s.component, vrs(j2, j1), 2, reals(0.1, bad)) == ERROR
    assert s.getReal([j1, j2]) == [0.3, -0.2]
    for x in (ref, s):
        x.doStep(0.1, 0.1)
    assert outputs(s, md) == outputs(ref, md)


def test_rejected_parameter_names_the_parameter_and_keeps_the_value(slaves, vr):
    s = slaves.new()
    s.setupExperiment(startTime=0.0)
    for name, value in [("mass", -1.0), ("dt", math.nan), ("com_fraction", 1.5)]:
        s.log.clear()
        assert raw(s, "fmi2SetReal", s.component, vrs(vr[name]), 1, reals(value)) == ERROR
        assert f"`{name}`" in s.log.text()
    assert raw(s, "fmi2SetInteger", s.component, vrs(vr["panels"]), 1, (ctypes.c_int * 1)(3)) == ERROR
    assert raw(s, "fmi2SetInteger", s.component, vrs(vr["drag_model"]), 1, (ctypes.c_int * 1)(9)) == ERROR
    s.enterInitializationMode()
    assert s.getReal([vr["mass"], vr["dt"], vr["com_fraction"]]) == [10.0, 0.0025, 0.12]
    assert s.getInteger([vr["panels"], vr["drag_model"]]) == [40, 1]
    s.exitInitializationMode()
    # Parameters are fixed after initialization.
    s.log.clear()
    assert raw(s, "fmi2SetReal", s.component, vrs(vr["mass"]), 1, reals(11.0)) == ERROR
    assert "fixed" in s.log.text()


def test_unknown_value_reference_and_wrong_type_are_errors(slaves, vr):
    s = slaves.new()
    start(s, vr)
    assert raw(s, "fmi2GetReal", s.component, vrs(10_000), 1, reals(0.0)) == ERROR
    assert "unknown value reference 10000" in s.log.text()
    assert raw(s, "fmi2GetReal", s.component, vrs(vr["wake_vortices"]), 1, reals(0.0)) == ERROR
    assert raw(s, "fmi2GetBoolean", s.component, vrs(vr["x"]), 1, (ctypes.c_int * 1)(0)) == ERROR


def test_null_pointers_are_errors_not_crashes(slaves, vr):
    s = slaves.new()
    start(s, vr)
    c = s.component
    assert raw(s, "fmi2GetReal", c, None, 1, None) == ERROR
    assert "null pointer" in s.log.text()
    assert raw(s, "fmi2SetReal", c, vrs(vr["joint_angle[1]"]), 1, None) == ERROR
    assert raw(s, "fmi2GetReal", c, None, 0, None) == OK  # nothing asked, nothing read
    assert raw(s, "fmi2GetFMUstate", c, None) == ERROR
    assert raw(s, "fmi2SetFMUstate", c, None) == ERROR
    assert raw(s, "fmi2SerializedFMUstateSize", c, None, None) == ERROR
    assert raw(s, "fmi2DeSerializeFMUstate", c, None, 10, None) == ERROR
    assert raw(s, "fmi2GetRealStatus", c, LAST_SUCCESSFUL_TIME, None) == ERROR
    assert raw(s, "fmi2SetString", c, vrs(vr["mission_script"]), 1, (ctypes.c_char_p * 1)(None)) == ERROR
    for f, args in [("fmi2DoStep", (0.0, 0.05, 1)), ("fmi2Terminate", ()), ("fmi2Reset", ()),
                    ("fmi2GetReal", (vrs(0), 1, reals(0.0)))]:
        assert raw(s, f, None, *args) == ERROR, f
    raw(s, "fmi2FreeInstance", None)
    assert s._functions["fmi2Instantiate"](b"x", fmi2CoSimulation, s.guid.encode(), None, None, 0, 0) is None
    s.doStep(0.0, 0.05)  # the process and the instance are alive


def test_corrupt_serialized_state_is_an_error(slaves, vr):
    s = slaves.new()
    start(s, vr)
    state = ctypes.c_void_p()
    data = ctypes.create_string_buffer(b"not a state")
    assert raw(s, "fmi2DeSerializeFMUstate", s.component, data, len(data), ctypes.byref(state)) == ERROR
    assert "magic" in s.log.text()
    assert not state.value


def test_wrong_guid_and_model_exchange_are_refused(slaves):
    s = slaves.new(instantiate=False)
    log = Log()
    assert instantiate_raw(s, log, guid="{00000000-0000-0000-0000-000000000000}") is None
    assert "GUID" in log.text()
    log.clear()
    assert instantiate_raw(s, log, fmu_type=fmi2ModelExchange) is None
    assert "Co-Simulation" in log.text()


@pytest.mark.parametrize("uri,why", [
    ("http://example.org/resources", "not a file URI"),
    ("file://otherhost/resources", "otherhost"),
    ("file:///tmp/%zz", "percent"),
    ("C:\\resources", "not a file URI"),
])
def test_bad_resource_uri_is_refused_with_a_message(slaves, uri, why):
    s = slaves.new(instantiate=False)
    log = Log()
    assert instantiate_raw(s, log, resources=uri) is None
    assert why in log.text()
    assert log.messages[-1][0] == ERROR


def test_the_three_file_uri_forms_are_accepted(slaves):
    s = slaves.new(instantiate=False)
    path = pathlib.Path(s.unzipDirectory, "resources")
    assert " " in str(path)  # the extraction directory's name needs percent-encoding
    for uri in [path.as_uri(), "file:" + path.as_uri()[len("file://"):],
                "file://localhost" + path.as_uri()[len("file://"):]]:
        log = Log()
        c = instantiate_raw(s, log, resources=uri, logging_on=1)
        assert c is not None, (uri, log.text())
        assert not any(st >= WARNING for st, _, _ in log.messages), log.text()
        raw(s, "fmi2FreeInstance", c)


def test_missing_resource_directory_is_a_warning(slaves):
    s = slaves.new(instantiate=False)
    log = Log()
    c = instantiate_raw(s, log, resources="file:///nonexistent/biofish", logging_on=1)
    assert c is not None
    assert any(st == WARNING and "does not exist" in m for st, _, m in log.messages)
    raw(s, "fmi2FreeInstance", c)


def test_a_missing_mission_script_fails_initialization_naming_it(slaves, vr):
    # Missions are supported (test_mission.py); a path that names no file under
    # resources/ is refused at initialization with the path in the message, and
    # the same instance accepts a shipped mission after a reset.
    s = slaves.new(logging_on=True)
    s.setupExperiment(startTime=0.0)
    s.setString([vr["mission_script"]], ["missions/square.lua"])
    s.enterInitializationMode()
    assert s.getString([vr["mission_script"]]) == [b"missions/square.lua"]
    assert raw(s, "fmi2ExitInitializationMode", s.component) == ERROR
    assert 'mission_script = "missions/square.lua"' in s.log.text(), s.log.text()
    s.reset()
    s.log.clear()
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["dt"]], [0.01])
    s.setString([vr["mission_script"]], ["lua/missions/square_los.lua"])
    s.enterInitializationMode()
    assert raw(s, "fmi2ExitInitializationMode", s.component) == OK, s.log.text()
    assert "drives the spine" in s.log.text(), s.log.text()


def test_divergence_is_discarded_with_the_last_successful_time(slaves, vr):
    # A stiff servo (ω·dt = 1.5) overshoots a 0.3 rad setpoint and folds the
    # body through itself a few internal steps in.
    s = slaves.new()
    start(s, vr, {"dt": 0.01, "servo_frequency": 150.0})
    before = s.getFMUstate()
    s.setReal([vr["joint_angle[1]"]], [0.3])
    assert raw(s, "fmi2DoStep", s.component, 0.0, 1.0, 1) == DISCARD
    assert "diverged" in s.log.text()
    assert s.log.messages[-1][1] == "logStatusDiscard"
    t_ok = s.getRealStatus(LAST_SUCCESSFUL_TIME)
    assert 0.0 < t_ok < 1.0
    assert abs(t_ok / 0.01 - round(t_ok / 0.01)) < 1e-6  # a whole number of internal steps
    assert s.getBooleanStatus(TERMINATED) is True
    assert raw(s, "fmi2DoStep", s.component, 0.0, 1.0, 1) == ERROR  # stepFailed
    # Roll back to before the step and go on with a gentler input.
    s.setFMUstate(before)
    s.freeFMUstate(before)
    s.setReal([vr["joint_angle[1]"]], [0.0])
    s.doStep(0.0, 0.1)
    s.terminate()
    s.reset()
    start(s, vr, {"dt": 0.01})
    s.doStep(0.0, 0.5)


def test_logging_honours_logging_on_categories_and_escapes_percent(slaves, vr):
    quiet = slaves.new("quiet%d", logging_on=False)
    start(quiet, vr)
    quiet.doStep(0.0, 0.05)
    assert quiet.log.messages == []
    assert raw(quiet, "fmi2SetDebugLogging", quiet.component, 1, 1,
               (ctypes.c_char_p * 1)(b"logEvents")) == OK
    quiet.terminate()
    assert [c for _, c, _ in quiet.log.messages] == ["logEvents"]
    assert raw(quiet, "fmi2SetDebugLogging", quiet.component, 1, 1,
               (ctypes.c_char_p * 1)(b"logNothing")) == ERROR
    assert "logNothing" in quiet.log.text()

    loud = slaves.new("100% fish", logging_on=True)
    assert any("100%% fish" in m for _, _, m in loud.log.messages), loud.log.text()
