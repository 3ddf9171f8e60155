"""BioFish.fmu is a well-formed FMI 2.0 Co-Simulation FMU: fmpy's validation finds no
problem, the archive has the standard layout and the binary needs only system libraries."""

import subprocess
import zipfile

from fmpy.validation import validate_fmu


def test_fmpy_validation_reports_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_archive_layout_uses_forward_slashes(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        names = z.namelist()
    for required in [
        "modelDescription.xml",
        "binaries/linux64/BioFish.so",
        "resources/",
        "documentation/index.html",
    ]:
        assert required in names, required
    assert not any("\\" in n for n in names)


def test_capabilities_and_default_experiment(md):
    cs = md.coSimulation
    assert cs.modelIdentifier == "BioFish"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert not cs.needsExecutionTool
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 20.0, 0.05)


def test_the_issue_variables_have_si_units(md):
    by_name = {v.name: v for v in md.modelVariables}
    units = {u.name for u in md.unitDefinitions}
    expected = {"x": "m", "y": "m", "theta": "rad", "u": "m/s", "v": "m/s", "omega": "rad/s",
                "speed": "m/s", "force_x": "N", "force_y": "N", "moment": "N.m", "power": "W"}
    expected.update({f"joint_angle[{i}]": "rad" for i in range(1, 7)})
    expected.update({f"joint_torque[{i}]": "N.m" for i in range(1, 7)})
    expected.update({f"tail_angle[{i}]": "rad" for i in range(1, 11)})
    for name, unit in expected.items():
        assert by_name[name].unit == unit, name
        assert unit in units
    for i in range(1, 7):
        v = by_name[f"joint_angle[{i}]"]
        assert v.causality == "input" and float(v.start) == 0.0
    assert by_name["wake_vortices"].type == "Integer"
    assert by_name["mission_script"].type == "String" and by_name["mission_script"].start == ""


def test_model_structure_lists_every_output(md):
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    assert [u.variable for u in md.outputs] == outputs
    assert [u.variable for u in md.initialUnknowns] == outputs


def test_binary_depends_only_on_system_libraries(unzipdir):
    out = subprocess.run(["ldd", f"{unzipdir}/binaries/linux64/BioFish.so"],
                         capture_output=True, text=True, check=True).stdout
    allowed = ("linux-vdso", "libc.so", "libm.so", "libgcc_s.so", "libpthread.so",
               "libdl.so", "librt.so", "ld-linux")
    for line in out.strip().splitlines():
        assert any(a in line for a in allowed), line


def test_shipped_lua_scripts_are_in_the_resources(fmu_path):
    from conftest import ROOT
    lua = ROOT / "lua"
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
    expected = {f"resources/lua/{p.relative_to(lua).as_posix()}" for p in lua.rglob("*") if p.is_file()} \
        if lua.is_dir() else set()
    assert expected <= names, sorted(expected - names)
    if not lua.is_dir():
        assert not any(n.startswith("resources/lua/") for n in names)
