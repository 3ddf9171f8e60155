"""The named maneuvers of biofish_sweep (joint_angle setpoints through the FMU's servo)
against `biofish maneuver NAME --csv` (exact kinematics) with the same parameters,
and the metrics against closed forms."""

import csv
import math
import os
import subprocess

import numpy as np
import pytest

from conftest import ROOT

from biofish_sweep import Maneuver, parse, run_in_process
from biofish_sweep import metrics
from biofish_sweep.spec import SpecError

BIN = os.environ.get("BIOFISH_BIN", str(ROOT / "target" / "release" / "biofish"))
COLS = ["speed", "x", "y", "theta", "tail_root_angle", "energy"]

# (maneuver, duration, dt, tolerances). The FMU's inputs are servo setpoints
# (critically damped, 40 rad/s); the sweep feeds the servo's inverse
# q + 2q'/w + q''/w^2 evaluated at mid-step and held over the step, which the servo
# follows exactly only in continuous time. The hold leaves a ripple in the joint
# rates of order w^2 q' dt / 2, first order in dt: measured maximum differences
# over the run (docs/tail_design.md): cstart 1 s at 5 ms: speed 1.8e-3 m/s,
# position 0.5 mm, heading 2.1e-3 rad, tail root 2.3e-3 rad; turn 1.5 s at 10 ms:
# 5e-4 m/s, 0.2 mm, 5.5e-4 rad, 6.8e-4 rad; swim 1.5 s at 5 ms: 1.1e-3 m/s,
# 0.5 mm, 7.7e-4 rad, 8.4e-4 rad. The bounds are about twice those. The actuator
# energy integrates |Q q'| and so the ripple: 1.17, 1.23 and 1.13 times the
# command line's (bounded by 1.0 ... 1.4).
CASES = [
    ("cstart", 1.0, 0.005, dict(speed=4e-3, pos=1e-3, theta=5e-3, tail=5e-3)),
    ("turn", 1.5, 0.01, dict(speed=1.5e-3, pos=5e-4, theta=1.5e-3, tail=1.5e-3)),
    ("swim", 1.5, 0.005, dict(speed=2.5e-3, pos=1e-3, theta=2e-3, tail=2e-3)),
]


@pytest.mark.parametrize("name,duration,dt,tol", CASES, ids=[c[0] for c in CASES])
def test_a_named_maneuver_follows_the_command_line(fmu_path, tmp_path, name, duration, dt, tol):
    out = tmp_path / f"{name}.csv"
    subprocess.run([BIN, "maneuver", name, "--duration", str(duration), "--dt", str(dt), "--csv", str(out)],
                   check=True, capture_output=True)
    with open(out) as f:
        cli = {c: np.array(v, dtype=float) for c, v in zip(COLS, zip(*[[r[c] for c in COLS] for r in csv.DictReader(f)]))}
    sweep = parse({"grid": {"dt": [dt]}, "stop_time": duration, "maneuver": {"name": name}, "outputs": COLS})
    r = run_in_process(sweep.points()[0], fmu_path)
    assert r["status"] == "ok", r["error"]
    fmu = {c: np.array(r[f"series.{c}"]) for c in COLS}
    assert len(fmu["speed"]) == len(cli["speed"]) == round(duration / dt) + 1
    diff = {c: float(np.max(np.abs(fmu[c] - cli[c]))) for c in COLS}
    print(name, diff)
    assert diff["speed"] < tol["speed"]
    assert max(diff["x"], diff["y"]) < tol["pos"]
    assert diff["theta"] < tol["theta"]
    assert diff["tail_root_angle"] < tol["tail"]
    ratio = fmu["energy"][-1] / cli["energy"][-1]
    assert 1.0 < ratio < 1.4, ratio


def test_the_cstart_law_is_the_seeds_sequence():
    m = Maneuver(name="cstart")
    th = math.radians(80.0)
    # +thmax at 0.75 s, -thmax at 1.25 s, +thmax/2 at 1.75 s, 0 from 2.25 s, at rest there.
    for t, want in [(0.0, 0.0), (0.25, 0.0), (0.75, th), (1.25, -th), (1.75, th / 2), (2.25, 0.0), (3.0, 0.0)]:
        p, v, a = m.tail_root(t)
        assert p == pytest.approx(want, abs=1e-12) and abs(v) < 1e-9 and abs(a) < 1e-6, t
    # Eq. 1: the joints add up to the tail root, the head joint carries theta_LE = 0.
    q, _, _ = m.joints(1.0)
    assert q[0] == 0.0 and sum(q) == pytest.approx(m.tail_root(1.0)[0], rel=1e-14)


def test_circle_fits_recover_an_arc_and_cost_of_transport_its_definition():
    a = np.linspace(0.0, 1.5, 200)
    x, y = 3.0 + 2.5 * np.cos(a), -1.0 + 2.5 * np.sin(a)
    assert metrics.fit_circle_kasa(x, y) == pytest.approx(2.5, rel=1e-10)
    assert metrics.fit_circle_pratt(x, y) == pytest.approx(2.5, rel=1e-10)
    assert math.isnan(metrics.fit_circle_kasa(np.arange(10.0), 2 * np.arange(10.0)))
    # 1 m/s straight for 4 s, 3 W: over [2, 4] s, 6 J over 2 m for 10 kg -> 0.3 J/(kg m).
    t = np.linspace(0.0, 4.0, 401)
    s = {"t": t, "x": t.copy(), "y": 0 * t, "speed": 0 * t + 1.0, "energy": 3.0 * t}
    assert metrics.compute("cost_of_transport", {"from": 2.0}, s, 10.0) == pytest.approx(0.3, rel=1e-12)
    assert metrics.compute("energy", {}, s, 10.0) == pytest.approx(12.0)
    assert metrics.compute("speed_at", {"t": 2.25}, s, 10.0) == 1.0


@pytest.mark.parametrize("doc,message", [
    ({"stop_time": 1.0, "maneuver": {"name": "cstart"}}, "exactly one of [grid] and [samples]"),
    ({"grid": {"dt": [0.01]}, "maneuver": {"name": "cstart"}}, "stop_time is required"),
    ({"grid": {"dt": [0.01]}, "stop_time": 1.0, "maneuver": {"name": "loop"}}, "maneuver name 'loop'"),
    ({"grid": {"dt": [0.01]}, "stop_time": 1.0, "maneuver": {"name": "turn", "angle": 3}}, "unknown option"),
    ({"grid": {"k": {"logspace": [0, 2, 3]}}, "stop_time": 1.0, "maneuver": {"name": "turn"}}, "must be > 0"),
    ({"grid": {"dt": [0.01]}, "stop_time": 1.0, "maneuver": {"name": "turn"},
      "metrics": {"m": {"kind": "speed"}}}, "metrics.m: kind must be one of"),
    ({"grid": {"dt": [0.01, 0.01]}, "stop_time": 1.0, "maneuver": {"name": "turn"}}, "are the same run"),
])
def test_a_bad_sweep_file_is_refused_with_the_key_named(doc, message):
    with pytest.raises(SpecError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse(doc)


def test_latin_hypercube_samples_are_seeded_and_stratified():
    doc = {"samples": {"n": 8, "seed": 3, "ranges": {"tail_stiffness": {"min": 1.0, "max": 100.0, "log": True}}},
           "stop_time": 1.0, "maneuver": {"name": "swim"}}
    a = [p.values["tail_stiffness"] for p in parse(doc).points()]
    assert a == [p.values["tail_stiffness"] for p in parse(doc).points()]
    # One sample in each of the 8 equal bins of log10 K over [0, 2].
    bins = sorted(int(math.log10(k) / 0.25) for k in a)
    assert bins == list(range(8))
