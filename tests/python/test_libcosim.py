"""Every parameter is settable from libcosim (libcosimpy), which ignores FMI 2.0
Enumeration variables: the drag model, the coupling scheme and the integrator have
Integer twins (drag_model_code, coupling_code, integrator_code; docs/fmu.md). Through
fmpy a twin gives bit for bit the run of its Enumeration; through libcosim each one
takes effect."""

import numpy as np
import pytest
from fmpy import simulate_fmu

DT = 0.01
# One internal step: the explicit coupling and the explicit integrators diverge
# within a few steps with the stiff default tail (docs/fmu.md); one step shows
# that a setting took effect without running into that.
STOP = DT
# (Integer twin, Enumeration, a value other than the default)
TWINS = [("drag_model_code", "drag_model", 2), ("coupling_code", "coupling", 2),
         ("integrator_code", "integrator", 4)]
OUTPUTS = ["x", "y", "theta", "speed", "tail_root_angle"]


def fmpy_run(fmu_path, **params):
    r = simulate_fmu(fmu_path, stop_time=STOP, output_interval=DT, output=OUTPUTS,
                     start_values={"dt": DT, **params})
    return np.stack([r[n] for n in OUTPUTS])


@pytest.mark.parametrize("code,enumeration,value", TWINS)
def test_an_integer_twin_gives_the_run_of_its_enumeration(fmu_path, code, enumeration, value):
    by_code = fmpy_run(fmu_path, **{code: value})
    by_enum = fmpy_run(fmu_path, **{enumeration: value})
    default = fmpy_run(fmu_path)
    assert np.array_equal(by_code, by_enum)
    assert not np.array_equal(by_code, default), f"{code} = {value} changed nothing"


def libcosim_run(fmu_path, vr, integers=None):
    """One step of DT in libcosim; the last speed, x and the integer twins."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    execution = CosimExecution.from_step_size(step_size=int(DT * 1e9))
    slave = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=fmu_path, instance_name="fish"))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    execution.real_initial_value(slave, vr["dt"], DT)
    for name, value in (integers or {}).items():
        assert execution.integer_initial_value(slave, vr[name], value)
    assert execution.simulate_until(target_time=int(STOP * 1e9))
    reals = observer.last_real_values(slave, [vr["speed"], vr["x"]])
    codes = observer.last_integer_values(slave, [vr[c] for c, _, _ in TWINS])
    return reals, dict(zip([c for c, _, _ in TWINS], codes))


def test_libcosim_sets_every_integer_twin_and_each_takes_effect(fmu_path, vr):
    default, codes = libcosim_run(fmu_path, vr)
    assert codes == {"drag_model_code": 1, "coupling_code": 1, "integrator_code": 9}
    for code, enumeration, value in TWINS:
        reals, codes = libcosim_run(fmu_path, vr, {code: value})
        assert codes[code] == value, codes
        assert reals != default, f"{code} = {value} changed nothing in libcosim"
        # The run fmpy gives with the Enumeration: the final speed and x agree to
        # 1e-9 (measured 2e-13: the two importers' runs differ in the last bits,
        # while a setting that did not take effect differs by 1e-3 or more).
        reference = fmpy_run(fmu_path, **{enumeration: value})
        assert reals == pytest.approx([reference[3][-1], reference[0][-1]], rel=1e-9, abs=1e-9), code
    # Friction only slows: the ITTC-57 run ends slower than the inviscid one.
    friction, _ = libcosim_run(fmu_path, vr, {"drag_model_code": 2})
    assert friction[0] < default[0]
