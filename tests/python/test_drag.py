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
    # the loss exceeds the flat-plate estimate; measured ratio RATIO_MEASURED.
    assert 1.0 < lost / estimate < 2.0, (lost, estimate)


def test_the_friction_loss_scales_with_the_form_factor(fmu_path):
    _, paper = coast(fmu_path)
    _, k125 = coast(fmu_path, drag_model=2)
    _, k250 = coast(fmu_path, drag_model=2, drag_form_factor=2.5)
    ratio = (paper[-1] - k250[-1]) / (paper[-1] - k125[-1])
    # Friction is linear in k; the doubled drag also slows the vehicle more, which
    # lowers V^2 a little, so the ratio is just under 2 (measured RATIO_K).
    assert 1.9 < ratio < 2.0, ratio
