"""Fixtures of the BioFish.fmu importer tests: the packaged FMU, its extracted
directory, and slaves with a logger that records every message."""

import os
import pathlib
import shutil
import tempfile

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi1 import calloc, free

ROOT = pathlib.Path(__file__).resolve().parents[2]

# Status codes (fmi2Status).
OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4


def fmu_file() -> pathlib.Path:
    return pathlib.Path(os.environ.get("BIOFISH_FMU", ROOT / "target" / "fmu" / "BioFish.fmu"))


@pytest.fixture(scope="session")
def fmu_path() -> str:
    path = fmu_file()
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with `cargo xtask fmu` (cargo xtask test does)")
    return str(path)


@pytest.fixture(scope="session")
def unzipdir(fmu_path):
    d = extract(fmu_path, unzipdir=tempfile.mkdtemp(prefix="biofish fmu "))
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def md(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def vr(md):
    return {v.name: v.valueReference for v in md.modelVariables}


class Log:
    """fmi2CallbackFunctions whose logger records (status, category, message)."""

    def __init__(self):
        self.messages = []
        self.callbacks = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)

    def _log(self, env, name, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m for _, _, m in self.messages)

    def clear(self):
        self.messages.clear()


class Slaves:
    """Creates slaves on the extracted FMU and frees them at the end of a test."""

    def __init__(self, md, unzipdir):
        self.md, self.unzipdir, self.made = md, unzipdir, []

    def new(self, name="fish", logging_on=False, log=None, instantiate=True):
        log = log or Log()
        s = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        s.log = log
        if instantiate:
            s.instantiate(callbacks=log.callbacks, loggingOn=logging_on)
        self.made.append(s)
        return s

    def close(self):
        for s in self.made:
            if s.component:
                s.fmi2FreeInstance(s.component)
                s.component = None
            s.freeLibrary()


@pytest.fixture
def slaves(md, unzipdir):
    s = Slaves(md, unzipdir)
    yield s
    s.close()


def raw(slave, name, *args):
    """Calls an FMI function and returns its status instead of raising."""
    return slave._functions[name](*args)


def start(slave, vr, params=None, t0=0.0):
    """setupExperiment, the parameters (name -> value), initialization."""
    slave.setupExperiment(startTime=t0)
    for name, value in (params or {}).items():
        if isinstance(value, int):
            slave.setInteger([vr[name]], [value])
        else:
            slave.setReal([vr[name]], [value])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
