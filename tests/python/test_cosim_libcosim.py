"""The shipped example systems (examples/cosim/course.lua: BioFish.fmu flying the
square course, CurrentModel.fmu as sea and battery; examples/cosim/pilot.lua: the
same sea, BioFish.fmu steered by BioFishPilot.fmu) give the same outputs in
`biofish cosim` and in libcosim, which runs the SSP package `biofish cosim
--export-ssp` wrote: both masters use the same fixed step and Jacobi (libcosim's
fixed-step algorithm: every FMU steps, then all connections are transferred), so
every output at every communication point must agree to 1e-9 relative (measured:
bit for bit, the two masters make identical FMI calls)."""

import csv
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples" / "cosim"
# system file -> (its communication step in ns, which libcosim takes from the
# caller; a stop time in s that covers the first leg and the first turn)
SYSTEMS = {"course.lua": (50_000_000, 6.0), "pilot.lua": (100_000_000, 10.0)}
INTEGERS = {"fish.waypoint_index", "fish.wake_vortices", "pilot.waypoint_index"}


def master() -> pathlib.Path:
    path = pathlib.Path(os.environ.get("BIOFISH_COSIM", ROOT / "target" / "release" / "biofish-cosim"))
    if not path.is_file():
        pytest.fail(f"{path} is missing: `cargo build --release -p biofish-cosim` (cargo xtask test does)")
    return path


def ours(tmp_path, system, stop):
    out = tmp_path / "out"
    subprocess.run([master(), system, "--stop", str(stop), "--out", out, "--quiet"], check=True)
    with open(out / "results.csv") as f:
        rows = list(csv.reader(f))
    return rows[0][1:], np.array([[float(x) for x in r] for r in rows[1:]])


def theirs(ssp, columns, steps, step_ns):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=step_ns)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    refs = {}
    for name, i in index.items():
        for v in execution.slave_variables(i):
            refs[f"{name}.{v.name.decode()}"] = (i, v.reference)
    rows = []
    for _ in range(steps):
        assert execution.step()
        row = []
        for c in columns:
            i, ref = refs[c]
            read = observer.last_integer_values if c in INTEGERS else observer.last_real_values
            row.append(read(i, [ref])[0])
        rows.append(row)
    return np.array(rows, dtype=float)


@pytest.mark.parametrize("name", sorted(SYSTEMS))
def test_the_example_system_agrees_with_libcosim(tmp_path, fmu_path, name):
    system, (step_ns, stop) = EXAMPLES / name, SYSTEMS[name]
    ssp = tmp_path / "system.ssp"
    subprocess.run([master(), system, "--stop", str(stop), "--export-ssp", ssp], check=True)
    columns, data = ours(tmp_path, system, stop)
    steps = round(stop / (step_ns * 1e-9))
    assert len(data) == steps + 1 and abs(data[-1, 0] - stop) < 1e-12
    reference = theirs(ssp, columns, steps, step_ns)
    # Row 0 is the initial point (libcosim initializes on its first step).
    mine = data[1:, 1:]
    diff = np.abs(mine - reference)
    print(f"max |difference| {diff.max():.3g} over {mine.size} values")
    np.testing.assert_allclose(mine, reference, rtol=1e-9, atol=1e-12)
    # The run is not trivial: the fish moved and turned, the battery model ran.
    x, theta = columns.index("fish.x"), columns.index("fish.theta")
    assert mine[-1, x] > 5.0 and abs(mine[-1, theta]) > 0.1
    assert abs(mine[-1, columns.index("sea.current_u")] - 0.05) > 0.0
