"""The ambient-current inputs current_u, current_v under fmpy: a steady current is
still water seen from a frame moving with it (Galilean invariance, to round-off), a
current changed at communication points moves the vehicle reproducibly, and a bad
value is refused naming the input. (fmu/tests/fmi_import.rs checks the same inputs
against the library run with the same current, bit for bit.)"""

import math

import pytest
from fmpy import simulate_fmu

from conftest import ERROR, OK, raw, start

DT = 0.01
H = 0.05
POSE = ["x", "y", "theta", "force_x", "force_y", "moment", "power"]


def wave(t, i):
    return 0.2 * math.sin(2 * math.pi * t - 0.6 * i)


def run(slave, vr, n, current=None):
    """n communication steps of the spine wave; current(t) -> (u, v) or None."""
    joints = [vr[f"joint_angle[{i}]"] for i in range(1, 7)]
    rows = []
    for k in range(n):
        t = k * H
        slave.setReal(joints, [wave(t, i) for i in range(1, 7)])
        if current is not None:
            slave.setReal([vr["current_u"], vr["current_v"]], list(current(t)))
        slave.doStep(t, H)
        rows.append((t + H, slave.getReal([vr[n] for n in POSE])))
    return rows


def test_a_steady_current_is_still_water_seen_from_a_moving_frame(slaves, vr):
    u, v = 0.3, -0.2
    still, moving = slaves.new("still"), slaves.new("moving")
    start(still, vr, {"dt": DT})
    # The current's start value, set during initialization: the vehicle starts
    # at its speed through the water.
    moving.setupExperiment(startTime=0.0)
    moving.setReal([vr["dt"]], [DT])
    moving.enterInitializationMode()
    moving.setReal([vr["current_u"], vr["current_v"]], [u, v])
    moving.exitInitializationMode()
    a, b = run(still, vr, 20), run(moving, vr, 20)
    worst_x, worst_f = 0.0, 0.0
    for (t, p), (_, q) in zip(a, b):
        worst_x = max(worst_x, math.hypot(p[0] + u * t - q[0], p[1] + v * t - q[1]))
        worst_f = max(worst_f, max(abs(x - y) / 20.0 for x, y in zip(p[3:], q[3:])))
        assert p[2] == pytest.approx(q[2], abs=1e-12)
    print(f"position {worst_x:.1e} m, loads {worst_f:.1e} of 20 N")
    # Round-off, as in tests/hydro_current.rs (measured there: 1e-14 m, 3e-12 of the force).
    assert worst_x < 1e-9 and worst_f < 1e-9
    assert b[-1][1][1] < a[-1][1][1] - 0.15  # carried by v t = -0.2 m


def test_a_current_changed_at_communication_points_moves_the_vehicle_reproducibly(slaves, vr):
    gust = lambda t: (0.0, 0.4 if t >= 0.25 else 0.0)
    one, two, still = slaves.new("one"), slaves.new("two"), slaves.new("still")
    for s in (one, two, still):
        start(s, vr, {"dt": DT})
    a, b, c = run(one, vr, 20, gust), run(two, vr, 20, gust), run(still, vr, 20)
    assert a == b
    assert one.getReal([vr["current_v"]]) == [0.4]
    # From 0.25 s on the water moves at 0.4 m/s along +y: 0.3 m by 1 s. The
    # vehicle lags it (its centre of mass sits ahead of the centroid of the water
    # it displaces, so the gust's pressure gradient also turns it:
    # tests/hydro_current.rs); measured 0.214 m.
    drift = a[-1][1][1] - c[-1][1][1]
    print(f"drift {drift:.4f} m")
    assert 0.15 < drift < 0.3, drift


def test_simulate_fmu_takes_the_current_as_an_input_signal(fmu_path):
    import numpy as np

    t = np.arange(0.0, 1.0 + 1e-9, H)
    signal = np.zeros(len(t), dtype=[("time", float), ("current_u", float)])
    signal["time"], signal["current_u"] = t, 0.5
    r = simulate_fmu(fmu_path, stop_time=1.0, output_interval=H, input=signal,
                     start_values={"dt": DT}, output=["x"])
    s = simulate_fmu(fmu_path, stop_time=1.0, output_interval=H, start_values={"dt": DT}, output=["x"])
    # Coasting straight (spine still), 0.5 m/s more for 1 s.
    assert r["x"][-1] - s["x"][-1] == pytest.approx(0.5, rel=1e-6)


def test_a_bad_current_is_refused_naming_it_and_the_previous_value_kept(slaves, vr):
    s = slaves.new(logging_on=True)
    start(s, vr, {"dt": DT})
    import ctypes

    refs = (ctypes.c_uint * 1)(vr["current_u"])
    for bad in (float("nan"), 60.0):
        value = (ctypes.c_double * 1)(bad)
        assert raw(s, "fmi2SetReal", s.component, refs, 1, value) == ERROR
        assert "current_u" in s.log.text()
    assert s.getReal([vr["current_u"]]) == [0.0]
    s.doStep(0.0, H)
    assert raw(s, "fmi2SetReal", s.component, refs, 1, (ctypes.c_double * 1)(1.0)) == OK
