"""The binary's C ABI is the standard's (a C program built against fmpy's copy of
fmi2Functions.h links and runs, and a state serialized into a second instance
continues bit for bit), it exports the FMI 2.0 API and nothing else, and
instances and FMU states do not leak memory
(valgrind: 1000 instantiate/free cycles and a run with state get/set/serialize, without
and with a mission script, no
definitely or indirectly lost block; the "possibly lost" blocks are the thread pool's
thread-local storage, which lives as long as the process)."""

import pathlib
import shutil
import subprocess

import fmpy
import pytest

HERE = pathlib.Path(__file__).parent
HEADERS = pathlib.Path(fmpy.__file__).parent / "c-code"


# The Debian package of each tool the tests run (`.ci/run` installs them).
PACKAGES = {"gcc": "gcc", "nm": "binutils", "valgrind": "valgrind"}


def require(tool):
    """The tool's path; a missing tool fails the test rather than skipping it, so
    nothing the test command runs is silently left out."""
    path = shutil.which(tool)
    if path is None:
        pytest.fail(f"{tool} is not installed: `.ci/run` installs it (apt-get install {PACKAGES[tool]})")
    return path


@pytest.fixture(scope="module")
def program(unzipdir, md, vr, tmp_path_factory):
    gcc = require("gcc")
    assert (HEADERS / "fmi2Functions.h").is_file()
    bindir = pathlib.Path(unzipdir, "binaries", "linux64")
    exe = tmp_path_factory.mktemp("abi") / "abi_check"
    defines = [f"-DVR_DT={vr['dt']}", f"-DVR_X={vr['x']}", f"-DVR_WAKE={vr['wake_vortices']}",
               f"-DVR_MISSION={vr['mission_script']}",
               f"-DVR_JOINT1={vr['joint_angle[1]']}",
               "-DVR_OUTPUTS=" + ",".join(str(v.valueReference) for v in md.modelVariables
                                          if v.causality == "output" and v.type == "Real")]
    for i in range(2, 7):
        assert vr[f"joint_angle[{i}]"] == vr["joint_angle[1]"] + i - 1
    subprocess.run([gcc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-g", *defines,
                    f"-I{HEADERS}", str(HERE / "native" / "abi_check.c"), "-o", str(exe),
                    f"-L{bindir}", "-l:BioFish.so", f"-Wl,-rpath,{bindir}", "-lm"],
                   check=True)
    return exe


@pytest.fixture(scope="module")
def args(md, unzipdir):
    return [md.guid, pathlib.Path(unzipdir, "resources").as_uri()]


def test_c_program_links_against_the_standard_header_and_runs(program, args):
    out = subprocess.run([program, *args, "run", "1"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("default 2.0: t = 1,"), out.stdout
    # Over 1 s (20 steps) states are serialized at steps 0 and 25 > 20: one compared.
    assert "restored states compared = 1" in out.stdout, out.stdout


# The 34 functions of the FMI 2.0 Co-Simulation API (fmi2Functions.h: the common
# functions, the FMU-state and derivative functions, and the Co-Simulation ones).
FMI2_CS_API = {f"fmi2{name}" for name in """
    GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
    EnterInitializationMode ExitInitializationMode Terminate Reset
    GetReal GetInteger GetBoolean GetString SetReal SetInteger SetBoolean SetString
    GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize SerializeFMUstate
    DeSerializeFMUstate GetDirectionalDerivative
    SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep
    GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus GetStringStatus
""".split()}


def test_exports_only_the_fmi2_api(unzipdir):
    assert len(FMI2_CS_API) == 34
    nm = require("nm")
    out = subprocess.run([nm, "-D", "--defined-only", f"{unzipdir}/binaries/linux64/BioFish.so"],
                         capture_output=True, text=True, check=True).stdout
    # Every defined dynamic symbol, whatever its type (code, data, weak, ...):
    # "ADDRESS TYPE NAME"; versioned names are "NAME@VERSION".
    exported = {line.split()[-1].split("@")[0] for line in out.splitlines() if line.strip()}
    assert exported - FMI2_CS_API == set(), f"exported beyond the FMI 2.0 API: {sorted(exported - FMI2_CS_API)}"
    assert FMI2_CS_API - exported == set(), f"missing FMI 2.0 functions: {sorted(FMI2_CS_API - exported)}"


def valgrind(program, *argv):
    vg = require("valgrind")
    out = subprocess.run([vg, "--leak-check=full", "--errors-for-leak-kinds=definite,indirect",
                          "--error-exitcode=99", "--quiet", program, *argv],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-4000:]
    return out


def test_thousand_instantiate_free_cycles_do_not_leak(program, args):
    valgrind(program, *args, "cycles", "1000")


def test_run_with_state_get_set_serialize_does_not_leak(program, args):
    valgrind(program, *args, "run", "2")


def test_run_with_a_mission_and_its_states_does_not_leak(program, args):
    # The states carry the pilot's replay log; every restore rebuilds a Lua state.
    out = valgrind(program, *args, "run", "1.5", "lua/missions/square_los.lua")
    # states serialized at steps 0 and 25 of 30, both compared
    assert "restored states compared = 2" in out.stdout, out.stdout
