"""Derived metrics of one run, computed from the FMU's outputs at every step.

Definitions (the windows are [from, to] in simulation time, default the whole run):

- ``speed_at``: the centre-of-mass ``speed`` output at time ``t`` (the sample
  nearest to it; samples are one FMU step apart).
- ``mean_speed``: mean of ``speed`` over the window.
- ``turn_radius``: radius of the least-squares circle through the centre of mass's
  path over the window (``method = "kasa"``, the algebraic fit of Kåsa 1976, as the
  library's `biofish::control::fit_circle`; or ``"pratt"``, Pratt 1987, which has
  no bias towards small circles on short arcs). NaN for a straight path.
- ``energy``: the FMU's ``energy`` output (∫ Σ|Q_i q̇_i| dt, J) at the window's end
  minus its start.
- ``cost_of_transport``: energy over the window / (mass · distance), J/(kg·m), the
  distance being the length of the centre of mass's path over the window (not the
  net displacement), the mass the FMU's ``mass`` parameter. Divide by g = 9.81 m/s²
  for the dimensionless E/(m g d).
- ``peak_torque``: max over the window and the six actuated joints of
  |``joint_torque[i]``|, N·m.
- ``final``: the last value of any output (``output = "x"``).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np
from numpy.typing import NDArray

Series = Mapping[str, NDArray[np.float64]]
KINDS = ("speed_at", "mean_speed", "turn_radius", "energy", "cost_of_transport", "peak_torque", "final")

#: Outputs every metric may need; the runner always records them.
NEEDED = ["x", "y", "speed", "energy"] + [f"joint_torque[{i}]" for i in range(1, 7)]


def fit_circle_kasa(x: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """Kåsa's fit: least squares of x² + y² + Dx + Ey + F = 0 (data centred first)."""
    if len(x) < 3:
        return math.nan
    xc, yc = x - x.mean(), y - y.mean()
    a = np.column_stack([xc, yc, np.ones_like(xc)])
    b = -(xc * xc + yc * yc)
    sol, _, rank, _ = np.linalg.lstsq(a, b, rcond=None)
    if rank < 3:  # collinear points: no circle
        return math.nan
    cx, cy = -0.5 * sol[0], -0.5 * sol[1]
    r2 = cx * cx + cy * cy - sol[2]
    scale = float(np.max(np.hypot(xc, yc)))
    if not r2 > 0 or math.sqrt(r2) > 1e6 * max(scale, 1e-300):
        return math.nan
    return math.sqrt(float(r2))


def fit_circle_pratt(x: NDArray[np.float64], y: NDArray[np.float64]) -> float:
    """Pratt's fit: A z + B x + C y + D = 0, z = x² + y², under B² + C² − 4AD = 1,
    the generalised eigenvector of the scatter matrix with the smallest positive
    eigenvalue."""
    if len(x) < 3:
        return math.nan
    xc, yc = x - x.mean(), y - y.mean()
    z = xc * xc + yc * yc
    m = np.column_stack([z, xc, yc, np.ones_like(xc)])
    s = m.T @ m / len(x)
    n = np.array([[0, 0, 0, -2.0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [-2.0, 0, 0, 0]])
    vals, vecs = np.linalg.eig(np.linalg.solve(n, s))
    vals = np.real(vals)
    vecs = np.real(vecs)
    best = math.nan
    for k in np.argsort(vals):
        if vals[k] < -1e-12:
            continue
        a_, b_, c_, d_ = vecs[:, k]
        if abs(a_) < 1e-14:
            continue
        r2 = (b_ * b_ + c_ * c_ - 4 * a_ * d_) / (4 * a_ * a_)
        if r2 > 0:
            best = math.sqrt(float(r2))
            break
    return best


def _window(t: NDArray[np.float64], spec: Mapping[str, Any]) -> NDArray[np.bool_]:
    lo = float(spec.get("from", -math.inf))
    hi = float(spec.get("to", math.inf))
    return (t >= lo - 1e-9) & (t <= hi + 1e-9)


def compute(kind: str, spec: Mapping[str, Any], series: Series, mass: float) -> float:
    """One metric of `kind` with options `spec` from the recorded `series` (which has ``t``)."""
    t = series["t"]
    if kind == "speed_at":
        at = float(spec["t"])
        if at > t[-1] + 1e-9:
            raise ValueError(f"speed_at t = {at} s is after the run's end ({t[-1]} s)")
        return float(series["speed"][int(np.argmin(np.abs(t - at)))])
    w = _window(t, spec)
    if not w.any():
        raise ValueError(f"metric {kind}: the window {dict(spec)} holds no sample")
    if kind == "mean_speed":
        return float(np.mean(series["speed"][w]))
    if kind == "turn_radius":
        method = spec.get("method", "kasa")
        fit = {"kasa": fit_circle_kasa, "pratt": fit_circle_pratt}.get(method)
        if fit is None:
            raise ValueError(f"turn_radius method {method!r}: expected kasa or pratt")
        return fit(series["x"][w], series["y"][w])
    if kind in ("energy", "cost_of_transport"):
        e = series["energy"][w]
        # From the run's start the energy output starts at 0; a window takes the difference.
        spent = float(e[-1] - e[0]) if "from" in spec else float(e[-1])
        if kind == "energy":
            return spent
        x, y = series["x"][w], series["y"][w]
        distance = float(np.sum(np.hypot(np.diff(x), np.diff(y))))
        return spent / (mass * distance) if distance > 0 else math.nan
    if kind == "peak_torque":
        return float(max(np.max(np.abs(series[f"joint_torque[{i}]"][w])) for i in range(1, 7)))
    if kind == "final":
        return float(series[str(spec["output"])][-1])
    raise ValueError(f"metric kind {kind!r}: expected one of {', '.join(KINDS)}")
