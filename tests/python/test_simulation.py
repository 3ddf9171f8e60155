"""A sinusoidal spine wave drives the vehicle through fmpy, and the FMU is deterministic:
independent instances, FMU-state rollback, serialization and reset all reproduce a run
bit for bit."""

import ctypes
import math
import struct

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import OK, raw, start

DT = 0.01  # a quarter of the default steps keeps the API tests quick
H = 0.05


def wave(t, i, amplitude=0.2, frequency=1.0):
    """Travelling spine wave: joint i lags joint i-1 by 0.6 rad."""
    return amplitude * math.sin(2 * math.pi * frequency * t - 0.6 * i)


def output_refs(md):
    reals = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    ints = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Integer"]
    return reals, ints


def snapshot(slave, md):
    """Every output, reals as their bit patterns."""
    reals, ints = output_refs(md)
    return tuple(struct.pack("<d", x) for x in slave.getReal(reals)) + tuple(slave.getInteger(ints))


def run(slave, md, vr, t0, t1, amplitude=0.2):
    """Steps from t0 to t1 in steps of H with the spine wave; returns every snapshot."""
    joints = [vr[f"joint_angle[{i}]"] for i in range(1, 7)]
    record = []
    n = round((t1 - t0) / H)
    for k in range(n):
        t = t0 + k * H
        slave.setReal(joints, [wave(t, i, amplitude) for i in range(1, 7)])
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        record.append(snapshot(slave, md))
    return record


def test_spine_wave_for_five_seconds_gives_finite_outputs_and_motion(fmu_path):
    t = np.arange(0.0, 5.0 + 1e-9, H)
    dtype = [("time", float)] + [(f"joint_angle[{i}]", float) for i in range(1, 7)]
    signal = np.zeros(len(t), dtype=dtype)
    signal["time"] = t
    for i in range(1, 7):
        signal[f"joint_angle[{i}]"] = [wave(s, i) for s in t]
    outputs = ["x", "y", "theta", "u", "v", "omega", "speed", "force_x", "force_y", "moment",
               "power", "tail_root_angle", "wake_vortices"] + [f"tail_angle[{i}]" for i in range(1, 11)]
    # At the FMU's default internal step (the seed's 2.5 ms), as the README's example.
    r = simulate_fmu(fmu_path, stop_time=5.0, output_interval=H, input=signal, output=outputs)
    assert r["time"][-1] == pytest.approx(5.0)
    for name in outputs:
        assert np.all(np.isfinite(r[name])), name
    # The vehicle swims: it starts at 1.14 m/s and, inviscid (no drag model), the
    # spine wave can only speed it up, so over 5 s it covers at least 90 % of
    # 1.14 m/s x 5 s = 5.1 m. Measured 8.98 m at the default dt = 2.5 ms (9.20 m at
    # 0.01 s; a regression value from this code, docs/references.md); the upper
    # bound is twice that.
    travelled = math.hypot(r["x"][-1] - r["x"][0], r["y"][-1] - r["y"][0])
    print(f"travelled {travelled:.4f} m in 5 s")
    assert 5.1 < travelled < 18.0, travelled
    # The spine follows the wave: the six 0.2 rad joints add up, with their phase
    # lags, to a tail-root swing of 0.2·|Σ e^{-0.6ik}| ≈ 0.66 rad amplitude; the
    # servo lag and the fluid reduce it, but not below a quarter.
    swing = np.ptp(r["tail_root_angle"][len(t) // 2:])
    assert swing > 0.33, swing


def test_two_instances_in_one_process_match_a_single_instance(slaves, md, vr):
    alone = slaves.new("alone")
    start(alone, vr, {"dt": DT})
    reference = run(alone, md, vr, 0.0, 1.0)

    a, b = slaves.new("a"), slaves.new("b")
    start(a, vr, {"dt": DT})
    start(b, vr, {"dt": DT, "mass": 12.0, "initial_speed": 0.5})
    joints = [vr[f"joint_angle[{i}]"] for i in range(1, 7)]
    for k in range(len(reference)):
        t = k * H
        a.setReal(joints, [wave(t, i) for i in range(1, 7)])
        b.setReal(joints, [wave(t, i, amplitude=0.4) for i in range(1, 7)])
        a.doStep(t, H)
        b.doStep(t, H)
        assert snapshot(a, md) == reference[k], f"step {k}"
    assert snapshot(b, md) != reference[-1]


def test_get_set_state_rollback_continues_bit_identically(slaves, md, vr):
    s = slaves.new()
    start(s, vr, {"dt": DT})
    run(s, md, vr, 0.0, 0.5)
    state = s.getFMUstate()
    first = run(s, md, vr, 0.5, 1.0)
    s.setFMUstate(state)
    again = run(s, md, vr, 0.5, 1.0)
    assert again == first
    # Updating an existing FMU state in place, then rolling back to it.
    assert raw(s, "fmi2GetFMUstate", s.component, ctypes.byref(state)) == OK
    tail = run(s, md, vr, 1.0, 1.2)
    s.setFMUstate(state)
    assert run(s, md, vr, 1.0, 1.2) == tail
    s.freeFMUstate(state)


def test_serialized_state_continues_identically_in_a_fresh_instance(slaves, md, vr):
    s = slaves.new("original")
    start(s, vr, {"dt": DT, "mass": 11.0})
    run(s, md, vr, 0.0, 0.5)
    state = s.getFMUstate()
    data = s.serializeFMUstate(state)
    s.freeFMUstate(state)
    expected = run(s, md, vr, 0.5, 1.0)

    fresh = slaves.new("fresh")
    restored = fresh.deSerializeFMUstate(data)
    fresh.setFMUstate(restored)
    fresh.freeFMUstate(restored)
    assert fresh.getReal([vr["mass"]]) == [11.0]
    assert run(fresh, md, vr, 0.5, 1.0) == expected


def test_reset_then_rerun_is_identical(slaves, md, vr):
    s = slaves.new()
    start(s, vr, {"dt": DT})
    first = run(s, md, vr, 0.0, 0.5)
    s.terminate()
    s.reset()
    start(s, vr, {"dt": DT})
    assert run(s, md, vr, 0.0, 0.5) == first
    # Reset restores every start value: a changed parameter does not survive it.
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    assert s.getReal([vr["dt"], vr["mass"]]) == [0.0025, 10.0]


def test_variable_communication_steps_land_on_their_points(slaves, md, vr):
    s = slaves.new()
    start(s, vr, {"dt": DT})
    t = 0.0
    for h in [0.013, 0.05, 1e-4, 0.1, 0.0371]:
        s.doStep(t, h)
        t += h
        assert s.getRealStatus(2) == t  # fmi2LastSuccessfulTime
    assert all(math.isfinite(x) for x in s.getReal(output_refs(md)[0]))
    # A step that is a whole number of internal steps agrees with single steps.
    # The split points differ in the last bits only (a sub-step of t_target - t
    # instead of dt); the unsteady wake amplifies that to ~1e-8 relative over
    # 0.5 s (measured 1.4e-8), so 1e-6 is round-off here, while a lost or
    # doubled sub-step would differ by percent.
    one, many = slaves.new("one"), slaves.new("many")
    for x in (one, many):
        start(x, vr, {"dt": DT})
        x.setReal([vr["joint_angle[1]"]], [0.3])
    one.doStep(0.0, 0.5)
    for k in range(50):
        many.doStep(k * DT, DT)
    a, b = one.getReal(output_refs(md)[0]), many.getReal(output_refs(md)[0])
    assert a == pytest.approx(b, rel=1e-6, abs=1e-9)


def test_instances_stepping_in_parallel_threads_match_a_single_instance(slaves, md, vr):
    # ctypes releases the GIL during each FMI call, so the two slaves really run
    # at the same time; shared mutable state in the binary would show here.
    import threading

    alone = slaves.new("alone")
    start(alone, vr, {"dt": DT})
    reference = run(alone, md, vr, 0.0, 1.0)
    pair = [slaves.new("t1"), slaves.new("t2")]
    results = {}

    def worker(s):
        start(s, vr, {"dt": DT})
        results[s.instanceName] = run(s, md, vr, 0.0, 1.0)

    threads = [threading.Thread(target=worker, args=(s,)) for s in pair]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results["t1"] == reference
    assert results["t2"] == reference
