"""The passive tail's first natural frequency in water, from free-decay runs of BioFish.fmu.

The tail is a 10-link chain with a torsional spring K and damper D at each joint;
its inertia is the links' own plus the fluid's added mass, and the flow adds
damping. Rather than a mass matrix, this measures the frequency where it
matters: the vehicle coasts at 1 m/s, the tail root is stepped to 10 deg in
0.1 s and held, and the tail rings down. The tail's tip angle against the tail
root (the sum of the ten passive joint angles) is taken after 0.15 s, less its
final mean; the damped frequency is half the inverse of the mean spacing of its
first zero crossings. A light damping D = 0.3 N.m.s/rad keeps the ringing visible.

    python examples/sweeps/tail_frequency.py [FMU]

Output (this machine, BioFish.fmu of this commit): see docs/tail_design.md.
"""

import sys

import numpy as np

from biofish_sweep import parse, run_in_process

FMU = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/BioFish.fmu"
STIFFNESS = [20.0, 40.0, 80.0, 160.0, 320.0]

sweep = parse({
    "grid": {"tail_stiffness": STIFFNESS},
    "stop_time": 2.0,
    "parameters": {"dt": 0.005, "tail_damping": 0.3, "initial_speed": 1.0},
    "maneuver": {"name": "turn", "angle_deg": 10.0, "ramp_time": 0.1},
    "outputs": [f"tail_angle[{i}]" for i in range(1, 11)],
})
print("K [N.m/rad]  crossings  f_d [Hz]  f_d/sqrt(K/80) [Hz]")
for point in sweep.points():
    r = run_in_process(point, FMU)
    k = point.values["tail_stiffness"]
    if r["status"] != "ok":
        print(f"{k:10.1f}  {r['error']}")
        continue
    t = np.array(r["series.t"])
    tip = sum(np.array(r[f"series.tail_angle[{i}]"]) for i in range(1, 11))
    after = t > 0.15
    y = tip[after] - tip[after][-len(tip[after]) // 3:].mean()
    crossings = t[after][np.nonzero(np.signbit(y[1:]) != np.signbit(y[:-1]))[0]]
    first = crossings[:6]
    if len(first) < 3:
        print(f"{k:10.1f}  {len(crossings):9d}  (overdamped: too few crossings)")
        continue
    f = 1.0 / (2.0 * float(np.mean(np.diff(first))))
    print(f"{k:10.1f}  {len(crossings):9d}  {f:8.3f}  {f / np.sqrt(k / 80.0):8.3f}")
