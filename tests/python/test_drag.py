"""Skin friction through the FMU: `drag_model = 2` (ITTC-57) slows a coasting vehicle
at about the friction line's rate, and the loss scales with `drag_form_factor`
(docs/references.md, "Skin friction")."""

import math

import numpy as np
from fmpy import simulate_fmu

DT = 0.01
DURATION = 2.0


def coast(fmu_path, **params):
    """Speed history of a vehicle coasting straight (joint inputs zero) from 1.14 m/s."""
    r = simulate_fmu(fmu_path, stop_time=DURATION, output_interval=0.05, output=["speed"],
                     start_values={"dt": DT, **params})
    return r["time"], r["speed"]


def flat_plate_loss(time, speed, form_factor=1.25, nu=1e-6):
    """The speed lost to friction by dV/dt = -1/2 rho S C_f k V^2 / (m + m_a,surge),
    integrated along the run: S = 2.03 c x span, C_f = 0.075/(log10 Re - 2)^2,
    m = 10 kg, m_a,surge = rho pi (t/2)^2 span."""
    rho, span, chord, mass = 1000.0, 0.1217, 1.0, 10.0
    wetted = 2.03 * chord * span
    added = rho * math.pi * 0.06 ** 2 * span
    loss = 0.0
    for k in range(len(time) - 1):
        v = speed[k]
        cf = 0.075 / (math.log10(max(v * chord / nu, 1e5)) - 2.0) ** 2
        loss += (time[k + 1] - time[k]) * 0.5 * rho * wetted * cf * form_factor * v * v / (mass + added)
    return loss


def test_ittc_drag_slows_a_coasting_vehicle_at_the_friction_line_rate(fmu_path):
    t, paper = coast(fmu_path)
    _, ittc = coast(fmu_path, drag_model=2)
    assert np.all(ittc[1:] < paper[1:]), "friction only ever slows"
    lost = paper[-1] - ittc[-1]
    estimate = flat_plate_loss(t, ittc)
    print(f"FMU coasting {DURATION} s: friction took {lost:.4f} m/s, flat-plate estimate {estimate:.4f} m/s")
    # The slip over the section exceeds V (potential flow is faster over it), so
    # the loss exceeds the flat-plate estimate: measured 0.158 against 0.138 m/s
    # (ratio 1.15, as through the CLI); the bound admits twice that excess.
    assert 1.0 < lost / estimate < 1.3, (lost, estimate)


def test_the_friction_loss_scales_with_the_form_factor(fmu_path):
    _, paper = coast(fmu_path)
    _, k125 = coast(fmu_path, drag_model=2)
    _, k250 = coast(fmu_path, drag_model=2, drag_form_factor=2.5)
    lost1, lost2 = paper[-1] - k125[-1], paper[-1] - k250[-1]
    # Friction is linear in k, but a faster-slowing vehicle feels less of it
    # (drag ~ V^2): with dV/dt = -a k V^2, V = V0/(1 + x), x = a k V0 t, the loss is
    # V0 x/(1 + x); doubling k doubles x, so lost2/lost1 = 2(1 + x)/(1 + 2x) with
    # x = lost1/(V0 - lost1). Measured 1.772 against 1.757 from that law (C_f
    # rises as Re falls, a little more loss); asserted within 2 %, twice that.
    v0 = 1.14
    x = lost1 / (v0 - lost1)
    expected = 2.0 * (1.0 + x) / (1.0 + 2.0 * x)
    print(f"form factor 2.5 against 1.25: loss ratio {lost2 / lost1:.4f}, V^2 law {expected:.4f}")
    assert abs(lost2 / lost1 / expected - 1.0) < 0.02, (lost2 / lost1, expected)
