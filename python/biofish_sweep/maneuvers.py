"""The library's named maneuvers (`biofish maneuver cstart|turn|swim`,
src/coupling/cases.rs and src/bin/biofish/maneuver.rs) as joint-angle inputs of
BioFish.fmu.

The command line prescribes the spine's kinematics exactly: a tail-root profile
θ_TE(t) (quintic ramps, the C-start sequence, or a ramped-in sine) spread over the
six actuated joints by the seed's Eq. 1 (src/control/spine.rs, schedule.rs,
coupling/drive.rs). The FMU's inputs are instead *servo setpoints*: the joints
follow them through q̈ = ω²(q_set − q) − 2ω q̇ (ω = `servo_frequency`, 40 rad/s by
default), which lags a moving setpoint by about 2/ω = 50 ms. With
``feedforward=True`` (the default) the setpoint is the servo's inverse,
q_set = q + 2q̇/ω + q̈/ω², which the servo follows exactly in continuous time, so
the FMU reproduces the command line's motion up to the sample-and-hold of the
setpoint over each step (evaluated at the step's midpoint). The remaining
difference is measured in tests/python/test_sweep_maneuvers.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

Triple = tuple[float, float, float]


def fifth_order_ramp(u: float) -> Triple:
    """(P, dP/du, d²P/du²) of P(u) = (10 − 15u + 6u²)u³, clamped to [0, 1]."""
    if u <= 0.0:
        return (0.0, 0.0, 0.0)
    if u >= 1.0:
        return (1.0, 0.0, 0.0)
    u2 = u * u
    return (
        u2 * u * (10.0 - 15.0 * u + 6.0 * u2),
        30.0 * u2 * (1.0 - u) * (1.0 - u),
        60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
    )


#: Eq. 1 weights P(u_i) of the six actuated links on the default chain (s1, s2 at
#: the midpoints of links 1 and 6, equal links: u = 0, 0.2, …, 1).
WEIGHTS: tuple[float, ...] = tuple(fifth_order_ramp(i / 5.0)[0] for i in range(6))

#: When the C-start begins, s (the command line's CSTART_BEGIN).
CSTART_BEGIN = 0.25


def _ramp(t: float, t0: float, duration: float, p0: float, p1: float) -> Triple:
    """A quintic from rest at p0 (t0) to rest at p1 (t0 + duration)."""
    p, dp, ddp = fifth_order_ramp((t - t0) / duration)
    d = p1 - p0
    return (p0 + d * p, d * dp / duration, d * ddp / duration**2)


@dataclass(frozen=True)
class Maneuver:
    """A named maneuver and its parameters (the command line's options and defaults).

    - ``cstart``: ``theta_max_deg`` (80), ``maneuver_time`` (ΔTa, 2 s) from 0.25 s:
      θ_TE → +θmax, −θmax, +θmax/2, 0, each over ΔTa/4; initial speed 0.11 m/s.
    - ``turn``: ``angle_deg`` (30), ``ramp_time`` (1 s) from 0: a steady turn;
      initial speed 1.14 m/s.
    - ``swim``: ``amplitude_deg`` (30), ``frequency`` (1 Hz): θ_TE = A E(t) sin 2πft,
      E the fifth-order ramp over one period; initial speed 0.11 m/s.
    - ``cruise``: the spine straight; initial speed 1.14 m/s.
    """

    name: str
    theta_max_deg: float = 80.0
    maneuver_time: float = 2.0
    angle_deg: float = 30.0
    ramp_time: float = 1.0
    amplitude_deg: float = 30.0
    frequency: float = 1.0
    feedforward: bool = True

    @staticmethod
    def from_table(table: Mapping[str, Any]) -> "Maneuver":
        """Builds a maneuver from its TOML table (``name`` plus options)."""
        fields = dict(table)
        name = fields.pop("name", None)
        if name not in ("cstart", "turn", "swim", "cruise"):
            raise ValueError(f"maneuver name {name!r}: expected cstart, turn, swim or cruise")
        known = set(Maneuver.__dataclass_fields__) - {"name"}
        unknown = set(fields) - known
        if unknown:
            raise ValueError(f"maneuver {name}: unknown option(s) {sorted(unknown)}; known: {sorted(known)}")
        m = Maneuver(name=name, **fields)
        for key in ("maneuver_time", "ramp_time", "frequency"):
            value = getattr(m, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"maneuver {name}: {key} = {value!r} must be a positive number")
        return m

    def initial_speed(self) -> float:
        """The command line's initial speed for this maneuver, m/s."""
        return 0.11 if self.name in ("cstart", "swim") else 1.14

    def tail_root(self, t: float) -> Triple:
        """(θ_TE, θ̇_TE, θ̈_TE) at t, rad."""
        if self.name == "turn":
            return _ramp(t, 0.0, self.ramp_time, 0.0, math.radians(self.angle_deg))
        if self.name == "cstart":
            th = math.radians(self.theta_max_deg)
            q = self.maneuver_time / 4.0
            targets = (0.0, th, -th, th / 2.0, 0.0)
            k = min(max(int(math.floor((t - CSTART_BEGIN) / q)), -1), 3)
            if k < 0:
                return (0.0, 0.0, 0.0)
            return _ramp(t, CSTART_BEGIN + k * q, q, targets[k], targets[k + 1])
        if self.name == "swim":
            period = 1.0 / self.frequency
            tau = max(t, 0.0)
            e, de, dde = fifth_order_ramp(tau / period)
            de, dde = de / period, dde / period**2
            w = 2.0 * math.pi * self.frequency
            s, c = math.sin(w * tau), math.cos(w * tau)
            a = math.radians(self.amplitude_deg)
            return (a * e * s, a * (de * s + e * w * c), a * (dde * s + 2.0 * de * w * c - e * w * w * s))
        return (0.0, 0.0, 0.0)

    def joints(self, t: float) -> tuple[list[float], list[float], list[float]]:
        """Joint angles q1…q6 and their first two derivatives at t (Eq. 1, θ_LE = 0)."""
        te = self.tail_root(t)
        out: list[list[float]] = []
        for k in range(3):
            theta = [te[k] * w for w in WEIGHTS]
            out.append([theta[0]] + [theta[i] - theta[i - 1] for i in range(1, 6)])
        return out[0], out[1], out[2]

    def setpoints(self, t: float, dt: float, servo_frequency: float) -> list[float]:
        """The joint_angle inputs for the step [t, t + dt]."""
        if not self.feedforward:
            return self.joints(t + dt)[0]
        q, qd, qdd = self.joints(t + 0.5 * dt)
        w = servo_frequency
        return [q[i] + 2.0 * qd[i] / w + qdd[i] / (w * w) for i in range(6)]
