"""The hostile-script corpus (tests/hostile/*.lua) run through BioFish.fmu
with `mission_script`: every script that misbehaves is disabled with its
file:line (fmi2Warning from the step, the log names it), the vehicle keeps
stepping to the end; one that misbehaves while loading makes
fmi2ExitInitializationMode return fmi2Error with its file:line. Nothing hangs:
the instance is freed after each script, which closes its Lua state.
The same corpus runs through the CLI in tests/scripting_hostile.rs."""

import math
import pathlib

import pytest

from conftest import ERROR, OK, WARNING, raw

HOSTILE = pathlib.Path(__file__).resolve().parents[1] / "hostile"
DT = 0.01
STEP = 0.05
STEPS = 6


def corpus():
    for path in sorted(HOSTILE.glob("*.lua")):
        head = {}
        for line in path.read_text().splitlines()[:3]:
            for key in ("-- expect:", "-- expect-load:"):
                if line.startswith(key):
                    head[key] = line[len(key):].strip().split("|")
        yield pytest.param(path, head, id=path.stem)


def test_the_corpus_is_there():
    assert len(list(corpus())) >= 20


@pytest.mark.parametrize("path,head", list(corpus()))
def test_a_hostile_script_is_contained_by_the_fmu(slaves, vr, path, head):
    s = slaves.new(logging_on=True)
    s.setupExperiment(startTime=0.0)
    s.setReal([vr["dt"]], [DT])
    s.setString([vr["mission_script"]], [str(path)])
    s.enterInitializationMode()
    status = raw(s, "fmi2ExitInitializationMode", s.component)
    text = lambda: s.log.text()
    if "-- expect-load:" in head:
        assert status == ERROR, text()
        assert any(w in text() for w in head["-- expect-load:"]), text()
        assert f"{path.name}:" in text()
        return
    assert status in (OK, WARNING), text()
    statuses = [status]
    t = 0.0
    for _ in range(STEPS):
        statuses.append(raw(s, "fmi2DoStep", s.component, t, STEP, 1))
        t += STEP
    assert all(st in (OK, WARNING) for st in statuses), (statuses, text())
    expect = head["-- expect:"]
    if expect == ["none"]:
        assert WARNING not in statuses and "disabled" not in text(), text()
    else:
        assert statuses.count(WARNING) == 1, (statuses, text())
        assert "mission script disabled" in text()
        assert any(w in text() for w in expect), text()
        assert f"{path.name}:" in text(), text()
    assert math.isfinite(s.getReal([vr["x"]])[0])
    assert raw(s, "fmi2Terminate", s.component) == OK
